// The arm's chain read out of a compiled MuJoCo model (sim-private: it names mjModel).
#pragma once

#include "maintbot/robot/kinematics.hpp"
#include "maintbot/sim/detail/mujoco_support.hpp"

namespace maintbot::sim {

// The number N of arm joints j1..jN in `m` (throws InputError unless 6..8).
[[nodiscard]] int arm_dof(const mjModel* m);

// The chain of the arm joints in `m`. Joint frames are taken from the bodies at qpos0 (the arm
// joints must have zero reference and their anchor at the body origin); velocity limits come from
// the numeric "maintbot_velocity_limits", efforts from the actuators' ctrlrange. The camera frame
// is the optical (OpenCV) frame: MuJoCo's camera frame turned by pi about x.
[[nodiscard]] robot::SerialChain arm_chain_from_model(const mjModel* m);

}  // namespace maintbot::sim
