#include "maintbot/control/limits.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "maintbot/core/error.hpp"

namespace maintbot::control {

namespace internal {

void throw_config_error(std::string_view component, const std::string& message) {
  throw InputError(SourceLocation{}, message, std::string(component));
}

void require_positive(double value, std::string_view component, std::string_view name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw_config_error(component, std::string(name) + " must be finite and positive, got " +
                                      std::to_string(value));
  }
}

void require_non_negative(double value, std::string_view component, std::string_view name) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw_config_error(component, std::string(name) + " must be finite and non-negative, got " +
                                      std::to_string(value));
  }
}

void require_finite_pose(const Pose& X, std::string_view component, std::string_view name) {
  if (!all_finite(X.matrix())) {
    throw_config_error(component, std::string(name) + " must be finite");
  }
  const Rotation& R = X.linear();
  if (!(R.transpose() * R).isApprox(Rotation::Identity(), 1e-9) || R.determinant() < 0.0) {
    throw_config_error(component, std::string(name) + " must have a proper rotation");
  }
}

void joint_velocity_box(const JointLimits& limits, const JointVector& q, double margin,
                        double period, JointVector& lo, JointVector& hi) noexcept {
  lo.resize(q.size());
  hi.resize(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double a = limits.acceleration_max(i);
    const double v = limits.velocity_max(i);
    hi(i) = std::min(v, braking_speed(limits.position_max(i) - margin - q(i), a, period));
    lo(i) = -std::min(v, braking_speed(q(i) - limits.position_min(i) - margin, a, period));
  }
}

double scale_into_box(const JointVector& v, const JointVector& lo, const JointVector& hi) noexcept {
  double s = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v(i) > hi(i)) s = std::min(s, hi(i) / v(i));
    if (v(i) < lo(i)) s = std::min(s, lo(i) / v(i));
  }
  return std::max(s, 0.0);
}

}  // namespace internal

void validate_joint_limits(const JointLimits& limits, std::string_view component) {
  const int n = limits.dof();
  if (n < 1 || n > kMaxJoints || limits.position_max.size() != n ||
      limits.velocity_max.size() != n || limits.acceleration_max.size() != n) {
    internal::throw_config_error(component, "joint limits need one value per joint, 1..8 joints");
  }
  for (int i = 0; i < n; ++i) {
    const std::string joint = "joint " + std::to_string(i + 1) + " ";
    if (!(std::isfinite(limits.position_min(i)) && std::isfinite(limits.position_max(i)) &&
          limits.position_min(i) < limits.position_max(i))) {
      internal::throw_config_error(component,
                                   joint + "position limits must be finite with min < max");
    }
    internal::require_positive(limits.velocity_max(i), component, joint + "velocity_max");
    internal::require_positive(limits.acceleration_max(i), component, joint + "acceleration_max");
  }
}

}  // namespace maintbot::control
