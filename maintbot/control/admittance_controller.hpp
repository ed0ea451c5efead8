// R_A, the admittance controller of eq. (15), and the force/torque bias (tare) it needs.
//
// Reading of eq. (15). The paper writes, with u_A a velocity,
//   u_A = C⁻¹ (F_des − F_act − M ü_A − D u̇_A),   i.e.   M ü_A + D u̇_A + C u_A = F_des − F_act.
// We implement exactly that, per axis of the task frame: the commanded velocity u is the output of
// a second-order filter driven by the wrench error. At rest u = C⁻¹ (F_des − F_act), so in free
// space the tool approaches at |F_des|/c (20 mm/s for 10 N with c = 500) and in contact the
// position, which integrates u, keeps moving until F_act = F_des: zero steady-state force error
// whatever the contact stiffness. (The textbook alternative M ẍ + D ẋ + C x = F_des − F_act with
// u = ẋ stops after F_des/c = 20 mm in free space and leaves an error c/(c + k_env) in contact.)
// Against a spring k_env the closed loop is M F⃛ + D F̈ + C Ḟ + k_env F = k_env F_des, stable
// in continuous time for k_env < D·C/M = 25 kN/m with the paper's values (docs/control.md gives
// the sampled-data bounds at 50 Hz and 1 kHz).
//
// Discretization: exact zero-order hold of the wrench error over one period, on the state
// [∫u, u, u̇]. The command for the coming period is the mean of u over it, (∫u(T) − ∫u(0)) / T,
// so a robot that holds each velocity command for one period moves exactly as the continuous
// admittance would. The discrete poles are e^{s_i T} with s_i the (negative) roots of
// m s² + d s + c, inside the unit circle for every period T > 0: stable at 50 Hz and at 1 kHz.
// Explicit Euler would need T < 2/|s_fast| ≈ 42 ms (only a factor 2 from the paper's 50 Hz) and
// puts the fast pole at 1 + s_fast·T = 0.04 instead of e^{s_fast·T} = 0.38 at 50 Hz.
#pragma once

#include <array>

#include "maintbot/core/pose.hpp"

namespace maintbot::control {

// Diagonal M, D, C of eq. (15), one entry per task-frame axis [x y z rx ry rz]. Defaults are the
// paper's m_i = 5, d_i = 250, c_i = 500 (section VI-A).
struct AdmittanceParams {
  Vector6 mass = Vector6::Constant(5.0);
  Vector6 damping = Vector6::Constant(250.0);
  Vector6 stiffness = Vector6::Constant(500.0);
};

class AdmittanceController {
 public:
  // Computes the per-axis discretization for `period`. Throws InputError unless every m, d, c is
  // finite and positive (the filter is only stable then) and the period is positive.
  void configure(const AdmittanceParams& params, double period);

  // Bumpless start: u = V_K, u̇ = 0, so the first command continues from the current one.
  void reset(const Twist& V_K) noexcept;
  void reset_axis(int axis, double velocity) noexcept;

  // The task frame turned by R_new_old (old axes expressed in the new ones) since the last
  // period: the velocity state of the `active` axes is a physical twist and is re-expressed in the
  // new axes (the other axes' state takes no part). Without it a frame turning about its z carries
  // the x-y state along with it, and a compliant turn spirals off its axis.
  void rotate_frame(const Eigen::Matrix3d& R_new_old, const std::array<bool, 6>& active) noexcept;

  // One period of eq. (15) with the wrench error F_des − F_act (task frame K) held constant over
  // it. Returns the mean commanded velocity over the period, per axis.
  [[nodiscard]] Twist update(const Wrench& wrench_error_K) noexcept;

  // The filter state at the end of the last period.
  [[nodiscard]] const Vector6& velocity() const noexcept { return velocity_; }
  [[nodiscard]] const Vector6& velocity_rate() const noexcept { return velocity_rate_; }
  [[nodiscard]] const AdmittanceParams& params() const noexcept { return params_; }

 private:
  // Exact discretization of one axis: rows give [Δ∫u, u⁺, u̇⁺] from [u, u̇, e].
  struct AxisDiscretization {
    Eigen::Matrix3d map = Eigen::Matrix3d::Zero();
  };

  AdmittanceParams params_;
  double period_ = 0.0;
  std::array<AxisDiscretization, 6> axes_{};
  Vector6 velocity_ = Vector6::Zero();
  Vector6 velocity_rate_ = Vector6::Zero();
};

// Bias (tare) of the force/torque sensor: the mean of readings taken while nothing touches the
// tool, subtracted from later readings. Allocation-free, so it can run in the control cycle.
class ForceTorqueBias {
 public:
  void reset() noexcept;
  // Adds one unloaded reading; non-finite readings are ignored and reported false.
  bool add_sample(const Wrench& F_S) noexcept;
  [[nodiscard]] int sample_count() const noexcept { return count_; }
  // Mean of the samples so far (zero before the first).
  [[nodiscard]] Wrench bias() const noexcept;
  [[nodiscard]] Wrench remove(const Wrench& F_S) const noexcept { return F_S - bias(); }

 private:
  Wrench sum_ = Wrench::Zero();
  int count_ = 0;
};

// Re-expresses a wrench given in frame A (force, and torque about A's origin) in frame B (torque
// about B's origin): F_B = Ad(X_AB)ᵀ F_A, the dual of twist_adjoint().
[[nodiscard]] Wrench transform_wrench(const Pose& X_AB, const Wrench& F_A) noexcept;

}  // namespace maintbot::control
