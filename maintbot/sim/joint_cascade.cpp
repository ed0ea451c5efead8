#include "maintbot/sim/joint_cascade.hpp"

#include <algorithm>

#include "maintbot/core/error.hpp"

namespace maintbot::sim {

CascadeGains cascade_gains_for_inertia(const robot::VectorX& inertia, double velocity_bandwidth) {
  const auto n = inertia.size();
  CascadeGains g;
  g.kp_velocity = inertia * velocity_bandwidth;
  g.ki_velocity = g.kp_velocity * (velocity_bandwidth / 10.0);
  const double kp_position = velocity_bandwidth / 5.0;
  g.kp_position = robot::VectorX::Constant(n, kp_position);
  g.ki_position = robot::VectorX::Constant(n, kp_position * kp_position / 5.0);
  return g;
}

void JointCascade::configure(const CascadeGains& gains, const robot::JointLimits& limits,
                             double period_s, double max_acceleration) {
  max_acceleration_ = max_acceleration;
  gains_ = gains;
  limits_ = limits;
  dt_ = period_s;
  const auto n = limits.lower.size();
  q_ref_ = robot::VectorX::Zero(n);
  position_integral_ = robot::VectorX::Zero(n);
  velocity_integral_ = robot::VectorX::Zero(n);
  v_ff_ = robot::VectorX::Zero(n);
}

void JointCascade::reset(const robot::VectorX& q, const robot::VectorX& tau_hold) noexcept {
  q_ref_ = q.cwiseMax(limits_.lower).cwiseMin(limits_.upper);
  position_integral_.setZero();
  v_ff_.setZero();
  velocity_integral_ = tau_hold.cwiseQuotient(gains_.ki_velocity);
}

void JointCascade::set_state(const State& state) {
  const auto n = q_ref_.size();
  if (state.v_ff.size() != n || state.q_ref.size() != n || state.position_integral.size() != n ||
      state.velocity_integral.size() != n) {
    throw ScenarioError("joint cascade state of another size");
  }
  v_ff_ = state.v_ff;
  q_ref_ = state.q_ref;
  position_integral_ = state.position_integral;
  velocity_integral_ = state.velocity_integral;
}

CascadeStatus JointCascade::update(const robot::VectorX& q, const robot::VectorX& qd,
                                   const robot::VectorX& qd_command, robot::VectorX& tau) noexcept {
  bool saturated = false;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double v_max = limits_.velocity[i];
    const double dv = max_acceleration_ * dt_;
    v_ff_[i] = std::clamp(std::clamp(qd_command[i], -v_max, v_max), v_ff_[i] - dv, v_ff_[i] + dv);
    const double v_ff = v_ff_[i];
    q_ref_[i] = std::clamp(q_ref_[i] + v_ff * dt_, limits_.lower[i], limits_.upper[i]);
    // Position loop (PI) over the velocity loop (PI).
    const double e_q = q_ref_[i] - q[i];
    position_integral_[i] += e_q * dt_;
    const double qd_ref = std::clamp(
        v_ff + gains_.kp_position[i] * e_q + gains_.ki_position[i] * position_integral_[i], -v_max,
        v_max);
    const double e_v = qd_ref - qd[i];
    const double tau_max = limits_.effort[i];
    const double tau_unsat =
        gains_.kp_velocity[i] * e_v + gains_.ki_velocity[i] * (velocity_integral_[i] + e_v * dt_);
    // Anti-windup: integrate only while the motor is not saturated in the error's direction.
    if (std::abs(tau_unsat) < tau_max || tau_unsat * e_v < 0.0) velocity_integral_[i] += e_v * dt_;
    tau[i] = std::clamp(tau_unsat, -tau_max, tau_max);
    saturated = saturated || std::abs(tau_unsat) >= tau_max;
  }
  return saturated ? CascadeStatus::kSaturated : CascadeStatus::kOk;
}

}  // namespace maintbot::sim
