// The trial guard (issue 17): a trial that stops making progress ends as a device failure with its
// reason, decided on simulated time so the outcome does not depend on the machine's load. Progress
// is a skill primitive starting or ending; every primitive has its own time-out (λ), so a run that
// goes on this long without one is stuck. A wall-time limit is only the backstop.
#pragma once

#include <chrono>
#include <stdexcept>

#include "maintbot/robot/robot_decorator.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::experiments {

struct TrialGuardLimits {
  // Simulated time without a primitive starting or ending, far above the longest λ time-out
  // (an insertion's 55 s plus its travel, a long screw's turns).
  double no_progress_s = 600.0;
  // Wall time of the whole run, the backstop only (a fast trial takes 5-50 s here).
  double wall_s = 1800.0;
};

class TrialGuardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Stands in front of the robot the run drives; step() throws TrialGuardError once a limit is
// passed. The trial's primitive observers call progressed().
class TrialGuardRobot final : public robot::RobotDecorator {
 public:
  TrialGuardRobot(robot::RobotInterface& inner, TrialGuardLimits limits);

  void progressed() noexcept { last_progress_s_ = time_s(); }
  void step() override;

 private:
  TrialGuardLimits limits_;
  double last_progress_s_ = 0.0;
  std::chrono::steady_clock::time_point wall_start_;
  long steps_ = 0;
};

// Every primitive that starts or ends is progress for the trial guard:
// `observer` with every primitive's start and end reported to `guard` as progress, then passed on.
void guard_progress(skills::ApObserver& observer, TrialGuardRobot& guard);

}  // namespace maintbot::experiments
