#include "maintbot/skills/world_state.hpp"

namespace maintbot::skills {

WorldState WorldState::nominal(const model::Assembly& assembly, const Pose& X_WT_home) {
  WorldState w;
  w.robot.X_WT = X_WT_home;
  w.objects.resize(assembly.components().size());
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    w.objects[i].X_WC = assembly.X_WC(i);
    w.objects[i].source = PoseSource::kPrior;
  }
  return w;
}

Pose rest_on_support(const Pose& X_released, const Pose& X_WS) {
  const Vector3 n = X_WS.linear().col(2);
  Pose X = X_released;
  X.linear() =
      Eigen::Quaterniond::FromTwoVectors(X.linear().col(2), n).toRotationMatrix() * X.linear();
  X.translation() += n * n.dot(X_WS.translation() - X.translation());
  return X;
}

}  // namespace maintbot::skills
