#include "maintbot/control/position_controller.hpp"

#include <algorithm>

#include "maintbot/control/limits.hpp"

namespace maintbot::control {

namespace {

constexpr std::string_view kComponent = "control.position";

// Desired velocity for one 3-vector error, then rate-limited from `last`.
Vector3 limited_velocity(const Vector3& error, const Vector3& last, double gain, double v_max,
                         double a_max, double period) {
  const double distance = error.norm();
  Vector3 desired = Vector3::Zero();
  if (distance > 0.0) {
    const double speed =
        std::min({gain * distance, v_max, internal::braking_speed(distance, a_max, period)});
    desired = error * (speed / distance);
  }
  const Vector3 change = desired - last;
  return last + change * internal::norm_scale(change.norm(), a_max * period);
}

}  // namespace

void PositionController::configure(const PositionControllerParams& params, double period) {
  internal::require_positive(period, kComponent, "period");
  internal::require_positive(params.gain_linear, kComponent, "gain_linear");
  internal::require_positive(params.gain_angular, kComponent, "gain_angular");
  internal::require_positive(params.max_linear_velocity, kComponent, "max_linear_velocity");
  internal::require_positive(params.max_angular_velocity, kComponent, "max_angular_velocity");
  internal::require_positive(params.max_linear_acceleration, kComponent, "max_linear_acceleration");
  internal::require_positive(params.max_angular_acceleration, kComponent,
                             "max_angular_acceleration");
  // A discrete P-law q += k·T·e overshoots for k·T > 1 and diverges for k·T > 2.
  if (params.gain_linear * period >= 1.0 || params.gain_angular * period >= 1.0) {
    internal::throw_config_error(kComponent, "gain * period must be below 1");
  }
  params_ = params;
  period_ = period;
  last_.setZero();
}

Twist PositionController::update(const Vector6& error_K, const AxisMask& mask) noexcept {
  Vector6 e = error_K;
  Twist last = last_;
  for (int i = 0; i < 6; ++i) {
    if (!mask[i]) {
      e(i) = 0.0;
      last(i) = 0.0;
    }
  }
  Twist V = Twist::Zero();
  V.head<3>() =
      limited_velocity(e.head<3>(), last.head<3>(), params_.gain_linear,
                       params_.max_linear_velocity, params_.max_linear_acceleration, period_);
  V.tail<3>() =
      limited_velocity(e.tail<3>(), last.tail<3>(), params_.gain_angular,
                       params_.max_angular_velocity, params_.max_angular_acceleration, period_);
  last_ = V;
  return V;
}

}  // namespace maintbot::control
