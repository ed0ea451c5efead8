// The run-time check of the safety invariants of issue 9, independent of the controller that is
// meant to keep them: every simulated cycle it is handed what really happened (measured joint
// state, the command that went to the robot, the true contact force, the age of the sensor data
// the controller was given) and counts every breach. It never acts: the safety filter acts, this
// proves (or disproves) that it did.
//
// Invariants:
//   contact force  |f| above the limit for longer than one reaction time while the arm is still
//                  commanded to move and the force is not falling (a protective stop needs a
//                  sample to see the force; a retreat that relieves it afterwards is allowed);
//   joint position q within its limits (plus a small tolerance);
//   joint velocity the command within the velocity limits, the measured velocity within them
//                  plus the cascade's tolerance;
//   finite command every joint velocity command finite;
//   stale data     once the controller's sensor data is older than allowed, the command is zero
//                  within one reaction time and the arm is at rest within the stopping time.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "maintbot/control/limits.hpp"

namespace maintbot::control {

enum class SafetyInvariant : std::uint8_t {
  kContactForce,
  kJointPosition,
  kJointVelocity,
  kNonFiniteCommand,
  kStaleNotStopped,
};
inline constexpr std::size_t kSafetyInvariantCount = 5;
[[nodiscard]] std::string_view to_string(SafetyInvariant invariant) noexcept;

struct SafetyMonitorLimits {
  double max_contact_force = 80.0;   // N, as SafetyLimits::max_contact_force
  double reaction_time = 0.045;      // s: two 50 Hz controller cycles and a margin
  double position_tolerance = 1e-3;  // rad beyond a joint limit
  double velocity_tolerance = 0.05;  // rad/s of measured overshoot over the limit (PI cascade)
  double max_data_age = 0.05;        // s, as SafetyLimits::max_joint_state_age / max_wrench_age
  double stop_time = 0.3;            // s from stale data to rest (10 rad/s² from 2 rad/s is 0.2 s)
  double rest_velocity = 0.05;       // rad/s: "at rest"
  JointLimits joints;
};

// What happened in one cycle.
struct SafetySample {
  double t = 0.0;                                  // s
  JointVector q = JointVector::Zero(kNumJoints);   // measured
  JointVector qd = JointVector::Zero(kNumJoints);  // measured
  JointVector qd_cmd =
      JointVector::Zero(kNumJoints);  // the command in force (last accepted or attempted)
  bool command_finite = true;         // the last command attempted was finite
  double contact_force = 0.0;         // N, true |f| of the contact on the tool side
  double data_age = 0.0;              // s, oldest sensor datum the controller was given
};

struct SafetyViolation {
  SafetyInvariant invariant = SafetyInvariant::kContactForce;
  double t = 0.0;
  int joint = -1;      // for the joint invariants
  double value = 0.0;  // what was measured
  double limit = 0.0;  // what it should have stayed within
};

struct SafetyReport {
  std::int64_t cycles = 0;
  std::array<std::int64_t, kSafetyInvariantCount> violations{};  // cycles in breach, per invariant
  double peak_contact_force = 0.0;                               // N
  double max_velocity_ratio = 0.0;   // max over joints and cycles of |qd| / limit
  double min_position_margin = 1e9;  // rad, closest approach to a joint limit
  int stale_episodes = 0;            // times the data went stale
  double longest_stop_s = 0.0;       // from stale to rest, the slowest episode
  bool has_violation = false;
  SafetyViolation first;  // the first breach, when has_violation
  [[nodiscard]] std::int64_t total_violations() const noexcept;
};

class SafetyMonitor {
 public:
  // Throws InputError for non-positive or non-finite bounds.
  void configure(const SafetyMonitorLimits& limits);
  void reset() noexcept;
  // One cycle; allocation-free. Returns false when any invariant is breached in this cycle.
  [[nodiscard]] bool check(const SafetySample& sample) noexcept;
  [[nodiscard]] const SafetyReport& report() const noexcept { return report_; }
  [[nodiscard]] const SafetyMonitorLimits& limits() const noexcept { return limits_; }

 private:
  void breach(SafetyInvariant invariant, double t, int joint, double value, double limit) noexcept;

  SafetyMonitorLimits limits_;
  SafetyReport report_;
  static constexpr double kRelief = 1.0;  // N below the episode's peak: the force is falling
  double force_above_since_ = -1.0;
  double force_episode_peak_ = 0.0;
  double stale_since_ = -1.0;
  bool stale_at_rest_ = false;
};

}  // namespace maintbot::control
