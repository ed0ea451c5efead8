#include "maintbot/control/switching_controller.hpp"

#include <cmath>

namespace maintbot::control {

namespace {

constexpr std::string_view kComponent = "control.switching";

// Frame A: T's origin with W's axes. Commands leave the controller as twists in A (V_WT).
Pose tcp_with_world_axes(const Pose& X_WT) {
  Pose X_WA = Pose::Identity();
  X_WA.translation() = X_WT.translation();
  return X_WA;
}

bool move_is_finite(const Setpoint& move) noexcept {
  return internal::all_finite(move.X_WG.matrix()) && internal::all_finite(move.F_des_K);
}

}  // namespace

void SwitchingController::configure(const SwitchingControllerParams& params) {
  internal::require_positive(params.period, kComponent, "period");
  internal::require_non_negative(params.blend_time, kComponent, "blend_time");
  internal::require_finite_pose(params.X_TC, kComponent, "X_TC");
  internal::require_finite_pose(params.X_TS, kComponent, "X_TS");
  internal::require_finite_pose(params.X_TL, kComponent, "X_TL");
  position_.configure(params.position, params.period);
  admittance_.configure(params.admittance, params.period);
  ibvs_.configure(params.ibvs);
  ik_.configure(params.ik, params.joints, params.period);
  safety_.configure(params.safety, params.joints, params.period);
  params_ = params;
  X_ST_ = params.X_TS.inverse();
  bias_.reset();
  move_ = Setpoint{};
  move_pending_ = false;
  configured_ = true;
  reset();
}

void SwitchingController::set_move(const Setpoint& move) noexcept {
  pending_move_ = move;
  move_pending_ = true;
}

void SwitchingController::set_tool_frame(const Pose& X_TL) noexcept {
  params_.X_TL = X_TL;
  restart_ = true;
}

void SwitchingController::reset() noexcept {
  safety_.reset();
  position_.reset(Twist::Zero());
  admittance_.reset(Twist::Zero());
  last_V_WT_.setZero();
  blend_offset_.setZero();
  blend_remaining_ = 0.0;
  restart_ = true;
}

Pose SwitchingController::task_frame_pose(const Pose& X_WT) const noexcept {
  Pose X_WF = X_WT;
  switch (move_.frame) {
    case TaskFrame::kWorld:
      X_WF = Pose::Identity();
      X_WF.translation() = X_WT.translation();
      break;
    case TaskFrame::kTcp:
      break;
    case TaskFrame::kTool:
      X_WF = X_WT * params_.X_TL;
      break;
    case TaskFrame::kRgbd:
      X_WF = X_WT * params_.X_TC;
      break;
  }
  X_WF.linear() = X_WF.linear() * move_.R_FK;
  return X_WF;
}

void SwitchingController::stop(ControllerOutput& out) noexcept {
  safety_.stop(out.V_WT, out.qd);
  out.V_K.setZero();
  last_V_WT_.setZero();
  blend_offset_.setZero();
  blend_remaining_ = 0.0;
  restart_ = true;
}

ControlStatus SwitchingController::update(const ControllerInput& in,
                                          ControllerOutput& out) noexcept {
  out.ik_damping = 0.0;
  if (!configured_) {
    out.qd.setZero();
    out.V_WT.setZero();
    out.V_K.setZero();
    out.status = ControlStatus::kNotConfigured;
    return out.status;
  }
  if (move_pending_) {
    move_ = pending_move_;
    move_pending_ = false;
    restart_ = true;
  }
  bool any_position = false;
  bool any_force = false;
  bool any_visual = false;
  AxisMask position_axes{};
  AxisMask force_axes{};
  for (std::size_t i = 0; i < 6; ++i) {
    position_axes[i] = move_.axes[i] == AxisControl::kPosition;
    force_axes[i] = move_.axes[i] == AxisControl::kForce;
    any_position = any_position || position_axes[i];
    any_force = any_force || force_axes[i];
    any_visual = any_visual || move_.axes[i] == AxisControl::kVisual;
  }

  auto finish_stop = [&](ControlStatus status) {
    stop(out);
    out.status = status;
    return status;
  };

  if (!std::isfinite(in.time) || !internal::all_finite(in.q) ||
      !internal::all_finite(in.X_WT.matrix()) || !internal::all_finite(in.J) ||
      !internal::all_finite(in.F_S) || !internal::all_finite(params_.X_TL.matrix()) ||
      !move_is_finite(move_)) {
    return finish_stop(ControlStatus::kStoppedNonFinite);
  }
  const SensorStamps stamps{in.time, in.joint_state_stamp, in.wrench_stamp, in.features_stamp,
                            any_visual};
  ControlStatus status = safety_.check_sensors(stamps);
  if (is_stop(status)) return finish_stop(status);

  const Pose X_WK = task_frame_pose(in.X_WT);
  const Pose X_TK = in.X_WT.inverse() * X_WK;
  // Bias-free wrench, at T for the contact limit and in K for eq. (15) and the caller.
  const Wrench F_S = bias_.remove(in.F_S);
  out.F_K = transform_wrench(X_ST_ * X_TK, F_S);
  status = safety_.check_contact(transform_wrench(X_ST_, F_S));
  if (is_stop(status)) return finish_stop(status);
  const Pose X_AK = tcp_with_world_axes(in.X_WT).inverse() * X_WK;
  const Twist V_K_previous = twist_adjoint(X_AK.inverse()) * last_V_WT_;
  const bool restart = restart_;
  if (restart) {
    // Stateful laws continue from the last command.
    position_.reset(V_K_previous);
    admittance_.reset(V_K_previous);
  } else if (any_force) {
    // The admittance state is a twist in K; K may have turned since the last period.
    admittance_.rotate_frame(X_WK.linear().transpose() * R_WK_last_, force_axes);
  }
  R_WK_last_ = X_WK.linear();

  Twist V_position = Twist::Zero();
  if (any_position) {
    // Goal of K: K keeps its offset from T. Error of K relative to it, rotated into K.
    const Vector6 e_W = pose_error(X_WK, move_.X_WG * X_TK);
    Vector6 e_K;
    e_K.head<3>() = X_WK.linear().transpose() * e_W.head<3>();
    e_K.tail<3>() = X_WK.linear().transpose() * e_W.tail<3>();
    V_position = position_.update(e_K, position_axes);
  }
  Twist V_force = Twist::Zero();
  if (any_force) V_force = admittance_.update(move_.F_des_K - out.F_K);  // eq. (15)
  Twist V_visual = Twist::Zero();
  if (any_visual) {
    Twist V_C;
    status = ibvs_.update(in.features, move_.desired_features, V_C);  // eq. (16)
    if (is_stop(status)) return finish_stop(status);
    const Pose X_KC = X_TK.inverse() * params_.X_TC;
    V_visual = twist_adjoint(X_KC) * V_C;
  }

  Twist V_K;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto axis = static_cast<Eigen::Index>(i);
    switch (move_.axes[i]) {
      case AxisControl::kPosition:
        V_K(axis) = V_position(axis);
        break;
      case AxisControl::kForce:
        V_K(axis) = V_force(axis);
        break;
      case AxisControl::kVisual:
        V_K(axis) = V_visual(axis);
        break;
    }
  }
  if (restart) {
    // Only the stateless IBVS can jump; fade its offset to the previous command out.
    blend_offset_.setZero();
    for (std::size_t i = 0; i < 6; ++i) {
      const auto axis = static_cast<Eigen::Index>(i);
      if (move_.axes[i] == AxisControl::kVisual) {
        blend_offset_(axis) = V_K_previous(axis) - V_K(axis);
      }
    }
    blend_remaining_ = params_.blend_time;
    restart_ = false;
  }
  if (blend_remaining_ > 0.0) {
    V_K += blend_offset_ * (blend_remaining_ / params_.blend_time);
    blend_remaining_ -= params_.period;
  }
  out.V_K = V_K;

  Twist V_WT = twist_adjoint(X_AK) * V_K;
  status = combine(ControlStatus::kOk, safety_.limit_twist(V_WT));
  if (is_stop(status)) return finish_stop(status);
  JointVector qd;
  status = combine(status, ik_.update(in.J, in.q, V_WT, qd));
  if (is_stop(status)) return finish_stop(status);
  status = combine(status, safety_.limit_joint_velocity(in.q, qd));
  if (is_stop(status)) return finish_stop(status);

  out.qd = qd;
  out.V_WT = V_WT;
  out.ik_damping = ik_.damping();
  out.status = status;
  last_V_WT_ = V_WT;
  return status;
}

}  // namespace maintbot::control
