#include "maintbot/control/safety_filter.hpp"

#include <algorithm>
#include <cmath>

namespace maintbot::control {

namespace {

constexpr std::string_view kComponent = "control.safety";

bool fresh(double now, double stamp, double max_age) noexcept {
  return now - stamp <= max_age;  // false for NaN
}

}  // namespace

void SafetyFilter::configure(const SafetyLimits& limits, const JointLimits& joints, double period) {
  internal::require_positive(period, kComponent, "period");
  internal::require_positive(limits.max_linear_velocity, kComponent, "max_linear_velocity");
  internal::require_positive(limits.max_angular_velocity, kComponent, "max_angular_velocity");
  internal::require_positive(limits.max_linear_acceleration, kComponent, "max_linear_acceleration");
  internal::require_positive(limits.max_angular_acceleration, kComponent,
                             "max_angular_acceleration");
  internal::require_positive(limits.max_contact_force, kComponent, "max_contact_force");
  internal::require_positive(limits.max_contact_torque, kComponent, "max_contact_torque");
  internal::require_positive(limits.max_joint_state_age, kComponent, "max_joint_state_age");
  internal::require_positive(limits.max_wrench_age, kComponent, "max_wrench_age");
  internal::require_positive(limits.max_feature_age, kComponent, "max_feature_age");
  validate_joint_limits(joints, kComponent);
  limits_ = limits;
  joints_ = joints;
  period_ = period;
  reset();
}

void SafetyFilter::reset() noexcept {
  last_twist_.setZero();
  last_qd_.setZero(joints_.dof());
}

ControlStatus SafetyFilter::check_sensors(const SensorStamps& stamps) const noexcept {
  const bool ok =
      fresh(stamps.now, stamps.joint_state, limits_.max_joint_state_age) &&
      fresh(stamps.now, stamps.wrench, limits_.max_wrench_age) &&
      (!stamps.features_needed || fresh(stamps.now, stamps.features, limits_.max_feature_age));
  return ok ? ControlStatus::kOk : ControlStatus::kStoppedStaleSensor;
}

ControlStatus SafetyFilter::check_contact(const Wrench& F_T) const noexcept {
  if (!internal::all_finite(F_T)) return ControlStatus::kStoppedNonFinite;
  if (F_T.head<3>().norm() > limits_.max_contact_force ||
      F_T.tail<3>().norm() > limits_.max_contact_torque) {
    return ControlStatus::kStoppedForceLimit;
  }
  return ControlStatus::kOk;
}

ControlStatus SafetyFilter::limit_twist(Twist& V_WT) noexcept {
  if (!internal::all_finite(V_WT)) {
    V_WT.setZero();
    last_twist_.setZero();
    return ControlStatus::kStoppedNonFinite;
  }
  const double s_velocity =
      std::min(internal::norm_scale(V_WT.head<3>().norm(), limits_.max_linear_velocity),
               internal::norm_scale(V_WT.tail<3>().norm(), limits_.max_angular_velocity));
  V_WT *= s_velocity;
  // Both the previous and the scaled command lie in the (convex) velocity set, so every point of
  // the segment between them does too.
  const Twist change = V_WT - last_twist_;
  const double s_acceleration = std::min(
      internal::norm_scale(change.head<3>().norm(), limits_.max_linear_acceleration * period_),
      internal::norm_scale(change.tail<3>().norm(), limits_.max_angular_acceleration * period_));
  V_WT = last_twist_ + s_acceleration * change;
  last_twist_ = V_WT;
  return s_velocity < 1.0 || s_acceleration < 1.0 ? ControlStatus::kLimited : ControlStatus::kOk;
}

ControlStatus SafetyFilter::limit_joint_velocity(const JointVector& q, JointVector& qd) noexcept {
  if (q.size() != joints_.dof() || qd.size() != joints_.dof() || !internal::all_finite(q) ||
      !internal::all_finite(qd)) {
    qd.setZero();
    last_qd_.setZero(joints_.dof());
    return ControlStatus::kStoppedNonFinite;
  }
  JointVector lo;
  JointVector hi;
  internal::joint_velocity_box(joints_, q, 0.0, period_, lo, hi);
  const double s_velocity = internal::scale_into_box(qd, lo, hi);
  qd *= s_velocity;
  const JointVector change = qd - last_qd_;
  double s_acceleration = 1.0;
  for (Eigen::Index i = 0; i < qd.size(); ++i) {
    s_acceleration =
        std::min(s_acceleration,
                 internal::norm_scale(std::abs(change(i)), joints_.acceleration_max(i) * period_));
  }
  qd = last_qd_ + s_acceleration * change;
  // The box may have shrunk since the last command; intersect it with the reachable set. If the
  // two do not overlap, the position bound wins.
  bool clamped = false;
  for (Eigen::Index i = 0; i < qd.size(); ++i) {
    const double step = joints_.acceleration_max(i) * period_;
    double low = std::max(lo(i), last_qd_(i) - step);
    double high = std::min(hi(i), last_qd_(i) + step);
    if (low > high) {
      low = lo(i);
      high = hi(i);
    }
    const double v = std::clamp(qd(i), low, high);
    clamped = clamped || v != qd(i);
    qd(i) = v;
  }
  last_qd_ = qd;
  return s_velocity < 1.0 || s_acceleration < 1.0 || clamped ? ControlStatus::kLimited
                                                             : ControlStatus::kOk;
}

void SafetyFilter::stop(Twist& V_WT, JointVector& qd) noexcept {
  V_WT.setZero();
  qd.setZero();
  reset();
}

}  // namespace maintbot::control
