// Joint limits shared by the differential IK and the safety filter, and the small numeric helpers
// both use to turn position limits into velocity bounds that an acceleration-limited stop can keep.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "maintbot/core/pose.hpp"

namespace maintbot::control {

// Joint-space quantities of an arm of up to kMaxJoints joints: Eigen vectors of run-time size
// with fixed capacity, so sizing them never allocates (the control cycle's contract).
inline constexpr int kMaxJoints = 8;
inline constexpr int kNumJoints = 6;  // the default arm's (LWA4p)
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
using JointMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxJoints>;

// Limits of the arm, one entry per joint (the arm's file gives them: execution sets them from
// robot::Kinematics). Defaults are the Schunk LWA4p (DESIGN.md, "Facts to build on"): joints
// 1, 3, 5 within ±2π rad, joints 2, 4, 6 within ±2.094 rad, all 2.0 rad/s. The URDF gives no
// acceleration limit; 4 rad/s² (2 rad/s reached in 0.5 s) is our choice for a gentle arm.
struct JointLimits {
  JointVector position_min = (JointVector(kNumJoints) << -2 * std::numbers::pi, -2.094,
                              -2 * std::numbers::pi, -2.094, -2 * std::numbers::pi, -2.094)
                                 .finished();                             // rad
  JointVector position_max = -position_min;                               // rad
  JointVector velocity_max = JointVector::Constant(kNumJoints, 2.0);      // rad/s
  JointVector acceleration_max = JointVector::Constant(kNumJoints, 4.0);  // rad/s²

  [[nodiscard]] int dof() const noexcept { return static_cast<int>(position_min.size()); }
};

// Throws InputError (subject `component`) unless there are 1..kMaxJoints joints with one value
// each, min < max, velocities and accelerations are positive and everything is finite.
void validate_joint_limits(const JointLimits& limits, std::string_view component);

namespace internal {

// Throws InputError naming `component` and the field.
[[noreturn]] void throw_config_error(std::string_view component, const std::string& message);
void require_positive(double value, std::string_view component, std::string_view name);
void require_non_negative(double value, std::string_view component, std::string_view name);
void require_finite_pose(const Pose& X, std::string_view component, std::string_view name);

template <typename Derived>
[[nodiscard]] bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  // (m - m) is NaN exactly where m holds a NaN or an infinity.
  return ((m - m).array() == (m - m).array()).all();
}

// Largest speed toward a bound `distance` away from which a stop that lowers the speed by a·T per
// cycle (a = `acceleration`, T = `period`) still ends before the bound, for positions integrated
// as q += v·T. Such a stop from v = n·a·T + r (0 <= r < a·T) travels
// D(v) = T·(n + 1)·(v − a·T·n/2); D is continuous, increasing and D(v) = v·T + D(v − a·T), so a
// command at the bound this cycle can stay at the bound next cycle with exactly a·T less speed:
// the bound is always reachable under the acceleration limit. This inverts D. Zero for d <= 0.
[[nodiscard]] inline double braking_speed(double distance, double acceleration,
                                          double period) noexcept {
  if (!(distance > 0.0)) return 0.0;
  const double aT2 = acceleration * period * period;
  const double n = std::floor(0.5 * (std::sqrt(1.0 + 8.0 * distance / aT2) - 1.0));
  return distance / (period * (n + 1.0)) + 0.5 * acceleration * period * n;
}

// Per-joint velocity box [lo, hi] from the speed limit and the braking distance to the position
// limits shrunk by `margin` on each side; lo <= 0 <= hi always.
void joint_velocity_box(const JointLimits& limits, const JointVector& q, double margin,
                        double period, JointVector& lo, JointVector& hi) noexcept;

// Largest s in [0, 1] with lo <= s * v <= hi, given lo <= 0 <= hi.
[[nodiscard]] double scale_into_box(const JointVector& v, const JointVector& lo,
                                    const JointVector& hi) noexcept;

// Largest s in [0, 1] with |s * v| <= bound (bound > 0).
[[nodiscard]] inline double norm_scale(double norm, double bound) noexcept {
  return norm > bound ? bound / norm : 1.0;
}

}  // namespace internal
}  // namespace maintbot::control
