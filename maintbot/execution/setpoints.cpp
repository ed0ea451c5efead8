#include "maintbot/execution/setpoints.hpp"

#include <algorithm>

#include "maintbot/core/camera.hpp"

namespace maintbot::execution {

using skills::ControlMode;
using skills::ToolCmd;

control::AxisControl to_axis_control(ControlMode mode) noexcept {
  switch (mode) {
    case ControlMode::kFtc:
      return control::AxisControl::kForce;
    case ControlMode::kVsc:
      return control::AxisControl::kVisual;
    case ControlMode::kNone:
    case ControlMode::kPos:
      break;
  }
  return control::AxisControl::kPosition;
}

control::SwitchingControllerParams controller_params(const ExecutionProfile& profile,
                                                     const skills::HybridMove& hm,
                                                     const Pose& X_TC) {
  control::SwitchingControllerParams params = profile.controller;
  params.X_TC = X_TC;
  if (hm.speed > 0.0) {
    params.position.max_linear_velocity = std::min(params.position.max_linear_velocity, hm.speed);
  }
  for (std::size_t axis = 0; axis < 6; ++axis) {
    if (!hm.held[axis]) continue;
    const auto i = static_cast<Eigen::Index>(axis);
    params.admittance.mass[i] = profile.held_admittance.mass[i];
    params.admittance.damping[i] = profile.held_admittance.damping[i];
    params.admittance.stiffness[i] = profile.held_admittance.stiffness[i];
  }
  params.X_TS = Pose::Identity();
  params.X_TL = Pose::Identity();
  return params;
}

control::Setpoint setpoint_of(const skills::HybridMove& hm, double phi) {
  control::Setpoint s;
  s.frame = hm.frame;
  for (std::size_t i = 0; i < 6; ++i) s.axes[i] = to_axis_control(hm.control[i]);
  s.X_WG = rotated_about_own_z(hm.X_WG, phi);
  s.F_des_K = hm.F_des;
  // The wrist's symmetry turn phi turns the TCP about its own z; a task frame turned off a tcp or
  // tool frame keeps its axes in the world: R_FK' = Rz(-phi) R_FK.
  s.R_FK = hm.frame == TaskFrame::kWorld || hm.R_FK.isIdentity()
               ? hm.R_FK
               : Rotation(Eigen::AngleAxisd(-phi, Vector3::UnitZ()).toRotationMatrix() * hm.R_FK);
  return s;
}

std::vector<ServoMarker> servo_markers(const model::Assembly& assembly,
                                       const skills::WorldState& world, std::size_t servoed,
                                       const Pose& X_WCam) {
  std::vector<ServoMarker> out;
  const Pose X_CamW = X_WCam.inverse();
  const auto add = [&](std::size_t c) {
    const std::vector<Vector3>& markers = assembly.component(c).markers_C;
    for (std::size_t k = 0; k < markers.size(); ++k) {
      const Vector3 p = X_CamW * world.objects[c].X_WC * markers[k];
      if (p.z() <= 0.0) continue;
      ServoMarker m{static_cast<int>(c), static_cast<int>(k), {}};
      m.desired.s = project_normalized(p);
      m.desired.depth = p.z();
      out.push_back(m);
    }
  };
  add(servoed);
  for (std::size_t c = 0; c < world.objects.size(); ++c) {
    const bool in_place = world.objects[c].status == skills::ObjectStatus::kInPlace ||
                          assembly.component(c).is_base();
    if (c != servoed && in_place) add(c);
  }
  return out;
}

bool tool_command_of(const skills::SkillPrimitive& ap, const model::Assembly& assembly,
                     double screwdriver_speed, robot::ToolCommand& cmd) {
  const bool screwdriver =
      ap.tau.tool && assembly.tools()[*ap.tau.tool].kind == model::ToolKind::kScrewdriver;
  switch (ap.tau.cmd) {
    case ToolCmd::kAttach:
      cmd.action = robot::ToolAction::kAttach;
      cmd.tool = assembly.tools()[*ap.tau.tool].name;
      return true;
    case ToolCmd::kDetach:
      cmd.action = robot::ToolAction::kRelease;
      return true;
    case ToolCmd::kOpen:
      cmd.action = screwdriver ? robot::ToolAction::kDisengage : robot::ToolAction::kOpenGripper;
      return true;
    case ToolCmd::kClose:
      if (screwdriver) {
        // Picking a screw with the bit: a short low-torque turn engages the head.
        cmd.action = robot::ToolAction::kTurn;
        cmd.direction = robot::TurnDirection::kTighten;
        cmd.speed_rad_s = 2.0;
        cmd.torque_limit_nm = 0.05;
        cmd.angle_rad = 0.3;
      } else {
        cmd.action = robot::ToolAction::kCloseGripper;
      }
      return true;
    case ToolCmd::kUnscrew:
    case ToolCmd::kScrew:
      cmd.action = robot::ToolAction::kTurn;
      cmd.direction = ap.tau.cmd == ToolCmd::kUnscrew ? robot::TurnDirection::kLoosen
                                                      : robot::TurnDirection::kTighten;
      cmd.speed_rad_s = screwdriver_speed;
      cmd.torque_limit_nm = ap.tau.value;
      cmd.angle_rad = ap.tau.angle;
      return true;
    case ToolCmd::kTurnOut:
    case ToolCmd::kTurnIn:
    case ToolCmd::kCalibrate:
    case ToolCmd::kNone:
      return false;  // wrist motion or nothing for the tool
  }
  return false;
}

}  // namespace maintbot::execution
