#include "maintbot/control/admittance_controller.hpp"

#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "maintbot/control/limits.hpp"

namespace maintbot::control {

namespace {
constexpr std::string_view kComponent = "control.admittance";
}  // namespace

void AdmittanceController::configure(const AdmittanceParams& params, double period) {
  internal::require_positive(period, kComponent, "period");
  for (int i = 0; i < 6; ++i) {
    const std::string axis = "axis " + std::to_string(i) + " ";
    internal::require_positive(params.mass(i), kComponent, axis + "mass");
    internal::require_positive(params.damping(i), kComponent, axis + "damping");
    internal::require_positive(params.stiffness(i), kComponent, axis + "stiffness");
  }
  for (int i = 0; i < 6; ++i) {
    const double m = params.mass(i);
    const double d = params.damping(i);
    const double c = params.stiffness(i);
    // State [∫u, u, u̇] and the held input e: d/dt [∫u, u, u̇, e] = A_aug [∫u, u, u̇, e].
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A(0, 1) = 1.0;
    A(1, 2) = 1.0;
    A(2, 1) = -c / m;
    A(2, 2) = -d / m;
    A(2, 3) = 1.0 / m;
    const Eigen::Matrix4d E = (A * period).exp();
    // Rows: Δ∫u, u⁺, u̇⁺; columns: u, u̇, e (∫u enters nothing but itself).
    axes_[static_cast<std::size_t>(i)].map = E.block<3, 3>(0, 1);
  }
  params_ = params;
  period_ = period;
  velocity_.setZero();
  velocity_rate_.setZero();
}

void AdmittanceController::reset(const Twist& V_K) noexcept {
  velocity_ = V_K;
  velocity_rate_.setZero();
}

void AdmittanceController::reset_axis(int axis, double velocity) noexcept {
  velocity_(axis) = velocity;
  velocity_rate_(axis) = 0.0;
}

void AdmittanceController::rotate_frame(const Eigen::Matrix3d& R_new_old,
                                        const std::array<bool, 6>& active) noexcept {
  for (Vector6* state : {&velocity_, &velocity_rate_}) {
    Vector6 masked = Vector6::Zero();
    for (int i = 0; i < 6; ++i) {
      if (active[static_cast<std::size_t>(i)]) masked(i) = (*state)(i);
    }
    const Eigen::Vector3d linear = R_new_old * masked.head<3>();
    const Eigen::Vector3d angular = R_new_old * masked.tail<3>();
    for (int i = 0; i < 6; ++i) {
      if (active[static_cast<std::size_t>(i)]) (*state)(i) = i < 3 ? linear(i) : angular(i - 3);
    }
  }
}

Twist AdmittanceController::update(const Wrench& wrench_error_K) noexcept {
  Twist mean = Twist::Zero();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Matrix3d& P = axes_[static_cast<std::size_t>(i)].map;
    const Eigen::Vector3d x(velocity_(i), velocity_rate_(i), wrench_error_K(i));
    const Eigen::Vector3d next = P * x;
    mean(i) = next(0) / period_;
    velocity_(i) = next(1);
    velocity_rate_(i) = next(2);
  }
  return mean;
}

void ForceTorqueBias::reset() noexcept {
  sum_.setZero();
  count_ = 0;
}

bool ForceTorqueBias::add_sample(const Wrench& F_S) noexcept {
  if (!internal::all_finite(F_S)) return false;
  sum_ += F_S;
  ++count_;
  return true;
}

Wrench ForceTorqueBias::bias() const noexcept {
  return count_ > 0 ? Wrench(sum_ / count_) : Wrench::Zero();
}

Wrench transform_wrench(const Pose& X_AB, const Wrench& F_A) noexcept {
  const Rotation& R_AB = X_AB.linear();
  const Vector3& p_AB = X_AB.translation();
  Wrench F_B;
  F_B.head<3>() = R_AB.transpose() * F_A.head<3>();
  // Torque about B's origin: τ_B = τ_A − p_AB × f, then rotated into B.
  F_B.tail<3>() = R_AB.transpose() * (F_A.tail<3>() - p_AB.cross(F_A.head<3>()));
  return F_B;
}

}  // namespace maintbot::control
