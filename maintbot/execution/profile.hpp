// Execution profiles of `maintbot run --profile`: `paper` uses the paper's rates and gains
// (50 Hz control, 20 Hz vision, m = 5, d = 250, c = 500, k = 0.125); `fast` runs the same
// laws at 1 kHz with gains and speeds tuned for the simulated arm.
#pragma once

#include <string>
#include <string_view>

#include "maintbot/control/switching_controller.hpp"
#include "maintbot/robot/kinematics.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::execution {

struct ExecutionProfile {
  std::string name;
  double control_period = 0.02;  // s, the main controller
  control::SwitchingControllerParams controller;
  // The admittance on the axes a skill primitive marks held (skills::HybridMove::held): the TCP
  // is part of a stiff closed chain there (weld, thread, bore; 2e4–3e5 N/m in the cell), and the
  // free-space law (controller.admittance) would ring against it through the velocity loop's lag.
  control::AdmittanceParams held_admittance;
  skills::SkillParameters skills;
  double safe_height = 0.20;         // m above the table for transfers between places
  double via_tolerance = 0.004;      // m at intermediate points of a rough move
  double feature_settle_frames = 3;  // consecutive frames below the feature tolerance
  double screwdriver_speed = 6.0;    // rad/s of the bit
};

// Throws InputError for a name other than "paper" or "fast".
[[nodiscard]] ExecutionProfile make_profile(std::string_view name);

// The controller's joint limits for an arm: positions and speeds from its file (robot::Kinematics),
// the acceleration limit of `profile` (no robot file gives one) for every joint.
[[nodiscard]] control::JointLimits arm_joint_limits(const robot::Kinematics& kinematics,
                                                    const ExecutionProfile& profile);

}  // namespace maintbot::execution
