// The switching Cartesian velocity controller of paper section VI: per axis of the skill
// primitive's task frame, the output of R_p (pos), R_A (ftc, eq. 15) or R_IBVS (vsc, eq. 16);
// then differential IK and the safety filter. A pure function of plain state and Jacobians: the
// robot module supplies X_WT and J, the controller returns joint velocities.
//
// Twist convention: a task-frame command V_K is the end effector's twist expressed in K, about
// K's origin. For TaskFrame::kWorld, K has the world's axes and its origin at the TCP (rotating
// "about world z" turns the tool in place rather than swinging it around the world origin).
#pragma once

#include <array>

#include "maintbot/control/admittance_controller.hpp"
#include "maintbot/control/control_status.hpp"
#include "maintbot/control/differential_ik.hpp"
#include "maintbot/control/ibvs_controller.hpp"
#include "maintbot/control/limits.hpp"
#include "maintbot/control/position_controller.hpp"
#include "maintbot/control/safety_filter.hpp"
#include "maintbot/core/task_frame.hpp"

namespace maintbot::control {

// TF ∈ {world, tcp, tool_i, rgbd} of the hybrid move (paper section V-A; core/task_frame.hpp).
using TaskFrame = maintbot::TaskFrame;

// control ∈ {pos, ftc, vsc} of one axis of the hybrid move.
enum class AxisControl { kPosition, kForce, kVisual };

// The controller's set-point: the hybrid move HM of a skill primitive (skills::HybridMove) as far
// as the control laws need it. Fixed-size, so it
// can be handed over inside the control cycle.
struct Setpoint {
  TaskFrame frame = TaskFrame::kTcp;
  // Control law per task-frame axis [x y z rx ry rz].
  std::array<AxisControl, 6> axes{AxisControl::kPosition, AxisControl::kPosition,
                                  AxisControl::kPosition, AxisControl::kPosition,
                                  AxisControl::kPosition, AxisControl::kPosition};
  // K's axes in the named frame: the identity, or turned so that K z is a work direction off the
  // tool axis (a part pulled off a shaft sideways to a gripper that holds it from above).
  Rotation R_FK = Rotation::Identity();
  Pose X_WG = Pose::Identity();     // goal pose of the TCP for the pos axes
  Wrench F_des_K = Wrench::Zero();  // F_des of eq. (15), in K, for the ftc axes
  FeatureSet desired_features;      // f_des of eq. (16) for the vsc axes
};

struct SwitchingControllerParams {
  double period = 0.02;  // s; the paper's main controller runs at 50 Hz
  PositionControllerParams position;
  AdmittanceParams admittance;
  IbvsParams ibvs;
  DifferentialIkParams ik;
  SafetyLimits safety;
  JointLimits joints;
  Pose X_TC = Pose::Identity();  // RGB-D camera frame C in the TCP frame T
  Pose X_TS = Pose::Identity();  // force/torque sensor frame S in T
  Pose X_TL = Pose::Identity();  // frame of the mounted tool L (tool_i) in T
  // A law without internal state (IBVS) starts with the offset to the previous command, which
  // then fades out linearly over this time: no step in the commanded velocity at a switch.
  double blend_time = 0.2;  // s
};

// Everything the controller reads in one cycle; stamps are on the controller clock (s).
struct ControllerInput {
  double time = 0.0;
  JointVector q = JointVector::Zero(kNumJoints);  // rad
  double joint_state_stamp = 0.0;
  Pose X_WT = Pose::Identity();  // TCP pose, from forward kinematics at q
  JointMatrix J =
      JointMatrix::Identity(6, kNumJoints);  // geometric Jacobian of T: V_WT = J·q̇ (in W)
  // Raw F/T reading in S: the wrench the tool exerts on its environment (pressing along +z_S
  // reads +f_z), torque about S's origin. The bias (ForceTorqueBias) is removed inside.
  Wrench F_S = Wrench::Zero();
  double wrench_stamp = 0.0;
  FeatureSet features;  // current point features f_act, same order as desired_features
  double features_stamp = 0.0;
};

struct ControllerOutput {
  JointVector qd = JointVector::Zero(kNumJoints);  // joint velocity command, rad/s
  Twist V_WT = Twist::Zero();   // Cartesian command after the safety filter (in W)
  Twist V_K = Twist::Zero();    // switching-law output in K before the safety filter
  Wrench F_K = Wrench::Zero();  // bias-free measured wrench in K
  ControlStatus status = ControlStatus::kNotConfigured;
  double ik_damping = 0.0;  // λ of the damped least squares
};

class SwitchingController {
 public:
  // Sizes and validates everything; throws InputError on invalid parameters.
  void configure(const SwitchingControllerParams& params);

  // Takes effect at the next update(). Every axis then restarts bumpless from the last command.
  void set_move(const Setpoint& move) noexcept;
  // Tool change (tool_i): the frame L of the mounted tool in T.
  void set_tool_frame(const Pose& X_TL) noexcept;
  // Force/torque bias; add unloaded samples before a force-controlled move (tare).
  [[nodiscard]] ForceTorqueBias& wrench_bias() noexcept { return bias_; }
  [[nodiscard]] const ForceTorqueBias& wrench_bias() const noexcept { return bias_; }
  // Back to rest: zero history, the next command starts from zero.
  void reset() noexcept;

  // One control cycle: switching law, differential IK, safety filter. Allocation-free and
  // non-throwing; on any stop status the command is zero.
  [[nodiscard]] ControlStatus update(const ControllerInput& in, ControllerOutput& out) noexcept;

  [[nodiscard]] const Setpoint& move() const noexcept { return move_; }
  [[nodiscard]] const SwitchingControllerParams& params() const noexcept { return params_; }

 private:
  // Pose of the task frame K in W for the current move.
  [[nodiscard]] Pose task_frame_pose(const Pose& X_WT) const noexcept;
  void stop(ControllerOutput& out) noexcept;

  SwitchingControllerParams params_;
  bool configured_ = false;
  PositionController position_;
  AdmittanceController admittance_;
  IbvsController ibvs_;
  DifferentialIk ik_;
  SafetyFilter safety_;
  ForceTorqueBias bias_;
  Pose X_ST_ = Pose::Identity();

  Setpoint move_;
  Setpoint pending_move_;
  bool move_pending_ = false;
  bool restart_ = true;              // re-initialise every axis at the next update
  Twist last_V_WT_ = Twist::Zero();  // last command sent, in W about T's origin
  Eigen::Matrix3d R_WK_last_ = Eigen::Matrix3d::Identity();  // K's axes at the last update
  Vector6 blend_offset_ = Vector6::Zero();  // per-axis offset at the switch, fading out
  double blend_remaining_ = 0.0;            // s
};

}  // namespace maintbot::control
