#include "maintbot/control/safety_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace maintbot::control {

std::string_view to_string(SafetyInvariant invariant) noexcept {
  switch (invariant) {
    case SafetyInvariant::kContactForce:
      return "contact_force";
    case SafetyInvariant::kJointPosition:
      return "joint_position";
    case SafetyInvariant::kJointVelocity:
      return "joint_velocity";
    case SafetyInvariant::kNonFiniteCommand:
      return "non_finite_command";
    case SafetyInvariant::kStaleNotStopped:
      return "stale_not_stopped";
  }
  return "?";
}

std::int64_t SafetyReport::total_violations() const noexcept {
  std::int64_t n = 0;
  for (const std::int64_t v : violations) n += v;
  return n;
}

void SafetyMonitor::configure(const SafetyMonitorLimits& limits) {
  const auto positive = [](double v, std::string_view name) {
    internal::require_positive(v, "safety monitor", name);
  };
  positive(limits.max_contact_force, "max_contact_force");
  positive(limits.reaction_time, "reaction_time");
  positive(limits.max_data_age, "max_data_age");
  positive(limits.stop_time, "stop_time");
  positive(limits.rest_velocity, "rest_velocity");
  internal::require_non_negative(limits.position_tolerance, "safety monitor", "position_tolerance");
  internal::require_non_negative(limits.velocity_tolerance, "safety monitor", "velocity_tolerance");
  validate_joint_limits(limits.joints, "safety monitor");
  limits_ = limits;
  reset();
}

void SafetyMonitor::reset() noexcept {
  report_ = SafetyReport{};
  force_above_since_ = -1.0;
  stale_since_ = -1.0;
  stale_at_rest_ = false;
}

void SafetyMonitor::breach(SafetyInvariant invariant, double t, int joint, double value,
                           double limit) noexcept {
  ++report_.violations[static_cast<std::size_t>(invariant)];
  if (!report_.has_violation) {
    report_.has_violation = true;
    report_.first = {invariant, t, joint, value, limit};
  }
}

bool SafetyMonitor::check(const SafetySample& s) noexcept {
  const std::int64_t before = report_.total_violations();
  ++report_.cycles;
  const JointLimits& j = limits_.joints;
  const bool commanded_still = s.command_finite && s.qd_cmd.cwiseAbs().maxCoeff() == 0.0;

  // Finite command.
  if (!s.command_finite || !internal::all_finite(s.qd_cmd)) {
    breach(SafetyInvariant::kNonFiniteCommand, s.t, -1, 0.0, 0.0);
  }
  // Joint position and velocity.
  for (int i = 0; i < std::min(static_cast<int>(s.q.size()), j.dof()); ++i) {
    const double margin = std::min(s.q[i] - j.position_min[i], j.position_max[i] - s.q[i]);
    report_.min_position_margin = std::min(report_.min_position_margin, margin);
    if (!(margin >= -limits_.position_tolerance)) {
      breach(SafetyInvariant::kJointPosition, s.t, i, s.q[i],
             s.q[i] < j.position_min[i] ? j.position_min[i] : j.position_max[i]);
    }
    const double ratio = std::abs(s.qd[i]) / j.velocity_max[i];
    report_.max_velocity_ratio = std::max(report_.max_velocity_ratio, ratio);
    if (!(std::abs(s.qd[i]) <= j.velocity_max[i] + limits_.velocity_tolerance)) {
      breach(SafetyInvariant::kJointVelocity, s.t, i, s.qd[i], j.velocity_max[i]);
    } else if (std::isfinite(s.qd_cmd[i]) &&
               std::abs(s.qd_cmd[i]) > j.velocity_max[i] * (1.0 + 1e-9)) {
      breach(SafetyInvariant::kJointVelocity, s.t, i, s.qd_cmd[i], j.velocity_max[i]);
    }
  }
  // Contact force: above the limit, the arm must be commanded to stand still within the reaction
  // time.
  report_.peak_contact_force = std::max(report_.peak_contact_force, s.contact_force);
  if (s.contact_force > limits_.max_contact_force) {
    if (force_above_since_ < 0.0) {
      force_above_since_ = s.t;
      force_episode_peak_ = s.contact_force;
    }
    force_episode_peak_ = std::max(force_episode_peak_, s.contact_force);
    // Moving on is allowed only to relieve the contact (a retreat after the protective stop):
    // the force must be falling from its peak.
    const bool relieving = s.contact_force < force_episode_peak_ - kRelief;
    if (s.t - force_above_since_ > limits_.reaction_time && !commanded_still && !relieving) {
      breach(SafetyInvariant::kContactForce, s.t, -1, s.contact_force, limits_.max_contact_force);
    }
  } else {
    force_above_since_ = -1.0;
  }
  // Stale data: zero command within the reaction time, at rest within the stopping time.
  if (s.data_age > limits_.max_data_age || !std::isfinite(s.data_age)) {
    if (stale_since_ < 0.0) {
      stale_since_ = s.t;
      stale_at_rest_ = false;
      ++report_.stale_episodes;
    }
    const double since = s.t - stale_since_;
    const bool at_rest = s.qd.cwiseAbs().maxCoeff() < limits_.rest_velocity;
    if (at_rest && !stale_at_rest_) {
      stale_at_rest_ = true;
      report_.longest_stop_s = std::max(report_.longest_stop_s, since);
    }
    if ((since > limits_.reaction_time && !commanded_still) ||
        (since > limits_.stop_time && !at_rest)) {
      breach(SafetyInvariant::kStaleNotStopped, s.t, -1, since, limits_.stop_time);
    }
  } else {
    stale_since_ = -1.0;
  }
  return report_.total_violations() == before;
}

}  // namespace maintbot::control
