// The arm's chain read out of a compiled MuJoCo model (sim-private: it names mjModel).
#pragma once

#include "maintbot/robot/kinematics.hpp"
#include "maintbot/sim/detail/mujoco_support.hpp"

namespace maintbot::sim {

// The chain of the arm joints in `m`. Joint frames are taken from the bodies at qpos0 (the arm
// joints must have zero reference and their anchor at the body origin); velocity limits come from
// `velocity_limit` (MJCF has no field for them), efforts from the actuators' ctrlrange. The
// camera frame is the optical (OpenCV) frame: MuJoCo's camera frame turned by pi about x.
[[nodiscard]] robot::SerialChain arm_chain_from_model(const mjModel* m, double velocity_limit);

}  // namespace maintbot::sim
