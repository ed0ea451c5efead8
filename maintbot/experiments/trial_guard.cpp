#include "maintbot/experiments/trial_guard.hpp"

#include <fmt/format.h>

namespace maintbot::experiments {

TrialGuardRobot::TrialGuardRobot(robot::RobotInterface& inner, TrialGuardLimits limits)
    : RobotDecorator(inner),
      limits_(limits),
      last_progress_s_(inner.time_s()),
      wall_start_(std::chrono::steady_clock::now()) {}

void TrialGuardRobot::step() {
  RobotDecorator::step();
  const double t = time_s();
  if (t - last_progress_s_ > limits_.no_progress_s) {
    throw TrialGuardError(fmt::format(
        "no progress: no skill primitive started or ended for {:.0f} s of simulated time (at "
        "t = {:.1f} s)",
        limits_.no_progress_s, t));
  }
  // The wall clock is read once a simulated second (1000 steps of the 1 ms cell).
  if (++steps_ % 1000 == 0) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    if (wall > limits_.wall_s) {
      throw TrialGuardError(fmt::format(
          "wall-time backstop: the run took more than {:.0f} s of wall time (at t = {:.1f} s)",
          limits_.wall_s, t));
    }
  }
}

void guard_progress(skills::ApObserver& observer, TrialGuardRobot& guard) {
  observer.started = [&guard, next = std::move(observer.started)](const skills::ApStart& s) {
    guard.progressed();
    if (next) next(s);
  };
  observer.ended = [&guard, next = std::move(observer.ended)](const skills::ApRecord& ap,
                                                              const skills::WorldState& w) {
    guard.progressed();
    if (next) next(ap, w);
  };
}

}  // namespace maintbot::experiments
