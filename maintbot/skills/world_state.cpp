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

}  // namespace maintbot::skills
