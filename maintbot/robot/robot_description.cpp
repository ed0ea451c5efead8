#include "maintbot/robot/robot_description.hpp"

namespace maintbot::robot {

int RobotDescription::dof() const noexcept {
  int n = 0;
  for (const JointDescription& j : joints) n += j.moving ? 1 : 0;
  return n;
}

JointLimits RobotDescription::limits() const {
  const auto n = static_cast<Eigen::Index>(dof());
  JointLimits limits{VectorX(n), VectorX(n), VectorX(n), VectorX(n)};
  Eigen::Index i = 0;
  for (const JointDescription& j : joints) {
    if (!j.moving) continue;
    limits.lower[i] = j.lower;
    limits.upper[i] = j.upper;
    limits.velocity[i] = j.velocity;
    limits.effort[i] = j.effort;
    ++i;
  }
  return limits;
}

std::vector<ChainJoint> RobotDescription::chain_joints() const {
  std::vector<ChainJoint> chain;
  Pose X_PJ = Pose::Identity();  // from the last moving link (or the root) to here
  for (const JointDescription& j : joints) {
    X_PJ = X_PJ * j.X_PC;
    if (!j.moving) continue;
    chain.push_back({j.name, X_PJ, j.axis_C, j.type});
    X_PJ = Pose::Identity();
  }
  return chain;
}

Pose RobotDescription::tip_in_last_moving_link() const {
  Pose X_LT = Pose::Identity();
  for (auto it = joints.rbegin(); it != joints.rend() && !it->moving; ++it) {
    X_LT = it->X_PC * X_LT;
  }
  return X_LT;
}

}  // namespace maintbot::robot
