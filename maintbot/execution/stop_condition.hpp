// λ of a skill primitive (paper eq. 2) evaluated on one control cycle's readings: which
// predicates hold, and which failure signal a holding failure predicate or a time-out means.
// Pure functions over plain data, cheap enough for every cycle; only the *_signal functions,
// called once when a move ends, write a detail text.
#pragma once

#include <string>

#include "maintbot/control/switching_controller.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/skills/executor.hpp"
#include "maintbot/skills/primitive.hpp"

namespace maintbot::execution {

// What the predicates look at, as measured in the cycle.
struct CycleReadings {
  Pose X_WT = Pose::Identity();       // TCP
  Wrench F_K = Wrench::Zero();        // bias-free wrench in the task frame
  double peak_force_n = 0.0;          // largest |f_z| in K since the move started
  Vector3 p_start = Vector3::Zero();  // TCP position when the move started
  int settled_frames = 0;             // consecutive camera frames under the feature tolerance
  robot::ToolActivity tool = robot::ToolActivity::kIdle;
};

// `goal`: the move's set-point (pose reached is judged on its position-controlled axes only:
// compliant ones go where the contact lets them). `settle_frames`: frames a feature error must
// stay under its tolerance.
[[nodiscard]] bool predicate_holds(const skills::Predicate& p, const CycleReadings& r,
                                   const control::Setpoint& goal, int settle_frames) noexcept;

// λ's success part: any of `success` holds (all of them when `all_of`); false when empty.
[[nodiscard]] bool success_holds(const std::vector<skills::Predicate>& success, bool all_of,
                                 const CycleReadings& r, const control::Setpoint& goal,
                                 int settle_frames) noexcept;

// The signal a holding failure predicate ends the move with.
[[nodiscard]] skills::ApResult::Signal failure_signal(const skills::Predicate& p, const Wrench& F_K,
                                                      const robot::ToolStatus& tool,
                                                      std::string& detail);

// The signal of a move that ran out of time: a servo that did not converge lost its features, a
// contact that never came was not found, a tool that did not finish failed by its kind.
[[nodiscard]] skills::ApResult::Signal timeout_signal(const skills::SkillPrimitive& ap,
                                                      const std::vector<skills::Predicate>& success,
                                                      bool visual, bool wait_for_tool,
                                                      std::string& detail);

}  // namespace maintbot::execution
