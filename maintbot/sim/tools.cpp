// The tools on the simulated arm: the tool changer (attach and release on the flange), the
// gripper (fingers closing at a set speed and squeezing with the force limit; a grasp holds by
// friction alone; slip fault) and the screwdriver (bit speed loop with its clutch, engaging a
// screw head, coupling the bit to the screw, stall).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "maintbot/sim/detail/simulated_robot_impl.hpp"
#include "maintbot/sim/tool_limits.hpp"

namespace maintbot::sim {
namespace {

using robot::ToolActivity;

// Tool changer: the flange face must be on the tool's coupling face within these (pins centre
// the rest).
constexpr double kMountPositionTolerance = 0.003;  // m
constexpr double kMountAngleTolerance = 0.0524;    // rad, 3 degrees
// Screwdriver bit: engages a screw head only when aligned within these.
constexpr double kBitLateralTolerance = 0.001;  // m from the head's axis
constexpr double kBitAxialTolerance = 0.0015;   // m from the head's top
constexpr double kBitAngleTolerance = 0.0524;   // rad
constexpr double kBitKp = 0.05;                 // N m s/rad
constexpr double kBitKi = 2.0;                  // N m/rad
constexpr double kStallTime = 0.15;             // s at the clutch limit without turning
constexpr double kSpindleMaxSpeed = 20.0;       // rad/s (191 rpm) the bit's drive is rated for
// Gripper fingers: a position loop. Closing, its set-point runs in at the closing speed to a
// target beyond the closed fingers, so the drive saturates at the force limit wherever they stall
// (on a part, or on each other): the squeeze is the gripper's force limit, as on a
// force-controlled parallel gripper, and the pads meet a part at the closing speed, not faster.
constexpr double kFingerKp = 3000.0;          // N/m
constexpr double kFingerKd = 30.0;            // N s/m
constexpr double kFingerOvershoot = 0.005;    // m past the saturation point
constexpr double kFingerCloseSpeed = 0.1;     // m/s per finger
constexpr double kFingerSettleBand = 0.0003;  // m
constexpr double kFingerSettleTime = 0.05;    // s

// Where the closing set-point ends: past the closed fingers by what saturates the drive.
double finger_close_target(const ToolLayout& gripper) {
  return -(gripper.grip_force_n / kFingerKp + kFingerOvershoot);
}

}  // namespace

ToolLimits tool_limits() {
  // The tool changer locks in the step the flange arrives within its tolerances.
  return {kFingerCloseSpeed, kFingerSettleTime, 0.0, kSpindleMaxSpeed};
}

void SimulatedRobot::Impl::control_tools() noexcept {
  for (Tool& tool : tools) {
    if (tool.layout.type == ToolType::kGripper) {
      const double open_target = 0.5 * tool.layout.max_opening_m;
      const bool closing =
          gripper_closed && mounted >= 0 && &tools[static_cast<std::size_t>(mounted)] == &tool;
      // The slip fault: the squeeze is gone (a pressure drop) until the next gripper command.
      const double limit = slipped ? 0.0 : tool.layout.grip_force_n;
      if (closing) {
        const double close_target = finger_close_target(tool.layout);
        finger_setpoint = std::max(close_target, finger_setpoint - kFingerCloseSpeed * dt);
      } else {
        finger_setpoint = open_target;
      }
      for (std::size_t k = 0; k < 2; ++k) {
        const double x = data->qpos[tool.finger_qpos[k]];
        const double v = data->qvel[tool.finger_dof[k]];
        const double target = finger_setpoint;
        data->ctrl[tool.finger_actuator[k]] =
            std::clamp(kFingerKp * (target - x) - kFingerKd * v, -limit, limit);
      }
    } else {
      const double omega = data->qvel[tool.bit_spin_dof];
      const bool active = mounted >= 0 && &tools[static_cast<std::size_t>(mounted)] == &tool;
      const double omega_ref = (active && turning) ? turn_sign * turn_speed : 0.0;
      const double tau_max = active && turning ? turn_torque_limit : tool.layout.max_torque_nm;
      const double e = omega_ref - omega;
      const double unsat = kBitKp * e + kBitKi * (bit_integral + e * dt);
      if (std::abs(unsat) < tau_max || unsat * e < 0.0) bit_integral += e * dt;
      bit_torque = std::clamp(unsat, -tau_max, tau_max);
      data->ctrl[tool.bit_actuator] = active ? bit_torque : 0.0;
    }
  }
}

// The graspable component each finger pad touches (-1: none; the truth of what the fingers
// hold, for the ground truth and the slip fault).
std::array<int, 2> SimulatedRobot::Impl::pad_contacts(const Tool& tool) const noexcept {
  std::array<int, 2> touched{-1, -1};
  for (int c = 0; c < data->ncon; ++c) {
    const mjContact& con = data->contact[c];
    for (std::size_t k = 0; k < 2; ++k) {
      int other = -1;
      if (con.geom1 == tool.pad_geom[k]) other = con.geom2;
      if (con.geom2 == tool.pad_geom[k]) other = con.geom1;
      if (other < 0) continue;
      const int body = model->geom_bodyid[other];
      for (std::size_t i = 0; i < components.size(); ++i) {
        if (components[i].body == body && layout.components[i].graspable) {
          touched[k] = static_cast<int>(i);
        }
      }
    }
  }
  return touched;
}

void SimulatedRobot::Impl::update_gripper(Tool& tool) noexcept {
  if (!gripper_closed) {
    held = -1;
    return;
  }
  // Settled when the opening has stayed within kFingerSettleBand for kFingerSettleTime (the
  // pads chatter by micrometres on a part that is itself in contact elsewhere).
  const double opening = data->qpos[tool.finger_qpos[0]] + data->qpos[tool.finger_qpos[1]];
  if (std::abs(opening - settle_opening) > kFingerSettleBand) {
    settle_opening = opening;
    finger_still_time = 0.0;
  } else {
    finger_still_time += dt;
  }
  // Done once the fingers are still with the set-point at its end: the drive has its full
  // squeeze on whatever stopped them.
  const double close_target = finger_close_target(tool.layout);
  if (activity == ToolActivity::kBusy && finger_still_time >= kFingerSettleTime &&
      finger_setpoint <= close_target + 1e-9) {
    activity = ToolActivity::kDone;
  }
  // What the pads hold is whatever friction keeps between them: nothing here decides it. A part
  // is taken when both pads touch it and counts as held until neither does (a pad may lose
  // touch for a step while the part rocks).
  const std::array<int, 2> touched = pad_contacts(tool);
  const int between = touched[0] >= 0 && touched[0] == touched[1] ? touched[0] : -1;
  if (held < 0 && between >= 0) {
    held = between;
    held_since = data->time;
  } else if (held >= 0 && touched[0] != held && touched[1] != held) {
    held = between;
    held_since = data->time;
  }
  if (held >= 0 && !slipped && config.faults.grasp_slip_after_s >= 0.0 &&
      data->time - held_since >= config.faults.grasp_slip_after_s) {
    slipped = true;
  }
}

// The bit's hold on the screw it engaged: a joint coupling of the turn while the screw is in
// its thread, a weld (where the two are now) once it is free.
void SimulatedRobot::Impl::couple_bit(Tool& tool, std::size_t i) noexcept {
  mjModel* m = model.get();
  const Component& c = components[i];
  const bool threaded = c.thread && c.thread->engaged && tool.eq_spin[i] >= 0;
  if (threaded) {
    // Both hinges turn about their body's z (cell.cpp, cell_tools.cpp).
    const Vector3 bit_axis_W = body_pose(tool.bit_body).linear().col(2);
    const Vector3 screw_axis_W = body_pose(c.body).linear().col(2);
    const double sign = bit_axis_W.dot(screw_axis_W) < 0.0 ? -1.0 : 1.0;
    mjtNum* poly = m->eq_data + mjNEQDATA * tool.eq_spin[i];
    poly[1] = sign;
    poly[0] = data->qpos[c.thread->rz_qpos] - sign * data->qpos[tool.bit_spin_qpos];
    set_weld(tool.eq_bit[i], false, nullptr);
    m->eq_active[tool.eq_spin[i]] = 1;
  } else {
    if (tool.eq_spin[i] >= 0) m->eq_active[tool.eq_spin[i]] = 0;
    // The bit in the head's recess centres the screw on its own axis: the weld keeps how far
    // the screw sits along the bit and how it is turned, not how it was off the axis.
    Pose X_12 = relative_pose(tool.bit_body, c.body);
    const Vector3 z_screw = X_12.linear().col(2);
    const Vector3 z_bit(0.0, 0.0, z_screw.z() < 0.0 ? -1.0 : 1.0);
    X_12.linear() =
        Eigen::Quaterniond::FromTwoVectors(z_screw, z_bit).toRotationMatrix() * X_12.linear();
    X_12.translation().head<2>().setZero();
    set_weld(tool.eq_bit[i], true, &X_12);
  }
}

void SimulatedRobot::Impl::uncouple_bit(Tool& tool, std::size_t i) noexcept {
  set_weld(tool.eq_bit[i], false, nullptr);
  if (tool.eq_spin[i] >= 0) model->eq_active[tool.eq_spin[i]] = 0;
}

void SimulatedRobot::Impl::update_screwdriver(Tool& tool) noexcept {
  const double angle = data->qpos[tool.bit_spin_qpos];
  if (!turning) return;
  if (held < 0) {
    // Engage a screw head only when the bit is aligned with it within tolerance.
    const Pose X_WB = site_pose(tool.tip_site);
    const Vector3 bit_axis_W = X_WB.linear().col(2);
    for (std::size_t i = 0; i < components.size(); ++i) {
      if (tool.eq_bit[i] < 0 || components[i].head_site < 0) continue;
      const Pose X_WH = site_pose(components[i].head_site);
      const Vector3 n_W = X_WH.linear().col(2);
      const Vector3 d = X_WB.translation() - X_WH.translation();
      const double axial = d.dot(n_W);
      const double lateral = (d - axial * n_W).norm();
      const double angle_error = std::acos(std::clamp(-bit_axis_W.dot(n_W), -1.0, 1.0));
      if (lateral < kBitLateralTolerance && std::abs(axial) < kBitAxialTolerance &&
          angle_error < kBitAngleTolerance) {
        held = static_cast<int>(i);
        couple_bit(tool, i);
        turn_start_angle = angle;
        break;
      }
    }
  }
  const double turned = std::abs(angle - turn_start_angle);
  const double omega = data->qvel[tool.bit_spin_dof];
  const bool at_limit = std::abs(bit_torque) >= 0.98 * turn_torque_limit;
  stall_time = (at_limit && std::abs(omega) < 0.2 * turn_speed) ? stall_time + dt : 0.0;
  if (stall_time >= kStallTime) {
    stalled = true;
    turning = false;
    const bool tightened = turn_direction == robot::TurnDirection::kTighten;
    activity = tightened ? ToolActivity::kDone : ToolActivity::kFailed;
    message = tightened ? "" : "the screw needs more torque than the clutch limit";
  } else if (held >= 0 && turn_angle_goal > 0.0 && turned >= turn_angle_goal) {
    turning = false;
    activity = ToolActivity::kDone;
  }
}

robot::CommandResult SimulatedRobot::command_tool(const robot::ToolCommand& command) {
  Impl& s = *impl_;
  auto reject = [&](std::string why) {
    s.message = std::move(why);
    s.activity = ToolActivity::kFailed;
    return robot::CommandResult::kRejected;
  };
  Impl::Tool* tool = s.mounted >= 0 ? &s.tools[static_cast<std::size_t>(s.mounted)] : nullptr;
  s.message.clear();
  switch (command.action) {
    case robot::ToolAction::kAttach: {
      if (tool != nullptr) return reject("a tool is already mounted");
      auto it = std::find_if(s.tools.begin(), s.tools.end(),
                             [&](const Impl::Tool& t) { return t.layout.name == command.tool; });
      if (it == s.tools.end()) return reject("no tool named '" + command.tool + "'");
      const Pose X_WF = s.site_pose(s.flange_site);
      const Pose X_WK = s.site_pose(it->coupling_site);
      if (translation_distance(X_WF, X_WK) > kMountPositionTolerance ||
          rotation_angle(X_WF, X_WK) > kMountAngleTolerance) {
        return reject("the flange is not at the tool's coupling");
      }
      s.model->eq_active[it->eq_mount] = 1;
      s.mounted = static_cast<int>(it - s.tools.begin());
      s.activity = ToolActivity::kDone;
      return robot::CommandResult::kAccepted;
    }
    case robot::ToolAction::kRelease:
      if (tool == nullptr) return reject("no tool mounted");
      s.model->eq_active[tool->eq_mount] = 0;
      s.mounted = -1;
      s.turning = false;
      s.activity = ToolActivity::kDone;
      return robot::CommandResult::kAccepted;
    case robot::ToolAction::kOpenGripper:
    case robot::ToolAction::kCloseGripper: {
      if (tool == nullptr || tool->layout.type != ToolType::kGripper) {
        return reject("no gripper mounted");
      }
      const bool close = command.action == robot::ToolAction::kCloseGripper;
      // Closing starts from where the fingers are.
      if (close && !s.gripper_closed) {
        s.finger_setpoint =
            0.5 * (s.data->qpos[tool->finger_qpos[0]] + s.data->qpos[tool->finger_qpos[1]]);
      }
      s.gripper_closed = close;
      s.slipped = false;
      s.finger_still_time = 0.0;
      s.activity = close ? ToolActivity::kBusy : ToolActivity::kDone;
      return robot::CommandResult::kAccepted;
    }
    case robot::ToolAction::kTurn:
      if (tool == nullptr || tool->layout.type != ToolType::kScrewdriver) {
        return reject("no screwdriver mounted");
      }
      if (!(command.speed_rad_s > 0.0) || !(command.torque_limit_nm > 0.0)) {
        return reject("turn needs a positive speed and torque limit");
      }
      if (command.speed_rad_s > kSpindleMaxSpeed + 1e-9) {
        return reject("turn faster than the screwdriver's rated 20 rad/s");
      }
      s.turning = true;
      s.turn_direction = command.direction;
      // Bit z points into the screw, the thread axis out of it: loosening turns positively
      // about the thread axis, so negatively about the bit.
      s.turn_sign = command.direction == robot::TurnDirection::kLoosen ? -1.0 : 1.0;
      s.turn_speed = command.speed_rad_s;
      s.turn_torque_limit = std::min(command.torque_limit_nm, tool->layout.max_torque_nm);
      s.turn_angle_goal = command.angle_rad;
      s.turn_start_angle = s.data->qpos[tool->bit_spin_qpos];
      s.stall_time = 0.0;
      s.stalled = false;
      s.bit_integral = 0.0;
      s.activity = ToolActivity::kBusy;
      return robot::CommandResult::kAccepted;
    case robot::ToolAction::kStopTurn:
      if (tool == nullptr || tool->layout.type != ToolType::kScrewdriver) {
        return reject("no screwdriver mounted");
      }
      s.turning = false;
      s.activity = ToolActivity::kDone;
      return robot::CommandResult::kAccepted;
    case robot::ToolAction::kDisengage:
      if (tool == nullptr || tool->layout.type != ToolType::kScrewdriver) {
        return reject("no screwdriver mounted");
      }
      if (s.held >= 0) s.uncouple_bit(*tool, static_cast<std::size_t>(s.held));
      s.held = -1;
      s.turning = false;
      s.activity = ToolActivity::kDone;
      return robot::CommandResult::kAccepted;
  }
  return reject("unknown tool action");
}

robot::ToolStatus SimulatedRobot::tool_status() const {
  const Impl& s = *impl_;
  robot::ToolStatus status;
  status.activity = s.activity;
  status.message = s.message;
  if (s.mounted < 0) return status;
  const Impl::Tool& tool = s.tools[static_cast<std::size_t>(s.mounted)];
  status.mounted_tool = tool.layout.name;
  status.X_FT = tool.layout.X_KT;
  if (tool.layout.type == ToolType::kGripper) {
    status.gripper_closed = s.gripper_closed;
    status.gripper_opening_m =
        s.data->qpos[tool.finger_qpos[0]] + s.data->qpos[tool.finger_qpos[1]];
    // The fingers' drive effort (a real gripper's motor current): the squeeze once they stall.
    status.gripper_force_n = 0.5 * (std::abs(s.data->actuator_force[tool.finger_actuator[0]]) +
                                    std::abs(s.data->actuator_force[tool.finger_actuator[1]]));
  } else {
    status.bit_engaged = s.held >= 0;
    status.bit_angle_rad = std::abs(s.data->qpos[tool.bit_spin_qpos] - s.turn_start_angle);
    status.bit_torque_nm = s.bit_torque;
    status.bit_stalled = s.stalled;
  }
  return status;
}

}  // namespace maintbot::sim
