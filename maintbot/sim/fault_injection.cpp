#include "maintbot/sim/fault_injection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace maintbot::sim {

FaultInjectingRobot::FaultInjectingRobot(SimulatedRobot& robot, SimFaults built_with,
                                         TimedFaults faults,
                                         const control::SafetyMonitorLimits& monitor_limits)
    : RobotDecorator(robot), robot_(robot), faults_(faults), base_faults_(std::move(built_with)) {
  monitor_.configure(monitor_limits);
  robot_.read_joint_state(joints_);
  frozen_joints_ = joints_;
}

bool FaultInjectingRobot::stale() const noexcept { return robot_.time_s() < stale_until_; }

void FaultInjectingRobot::read_joint_state(robot::JointState& out) const {
  if (stale()) {
    out = frozen_joints_;
    return;
  }
  robot_.read_joint_state(out);
}

Wrench FaultInjectingRobot::wrist_wrench() const noexcept {
  return stale() ? frozen_wrench_ : robot_.wrist_wrench();
}

double FaultInjectingRobot::wrist_wrench_time_s() const noexcept {
  return stale() ? frozen_time_ : robot_.wrist_wrench_time_s();
}

bool FaultInjectingRobot::read_camera(robot::CameraFrame& out) const {
  if (!robot_.read_camera(out)) return false;
  const double t = robot_.time_s();
  if (!burst_done_ && faults_.feature_loss_start_s >= 0.0 && t >= faults_.feature_loss_start_s) {
    burst_done_ = true;
    burst_until_ = t + faults_.feature_loss_duration_s;
    camera_events_.push_back(
        {"feature_loss", t,
         fmt::format("no marker in any frame for {:.1f} s", faults_.feature_loss_duration_s)});
  }
  // Frames keep arriving (new sequence numbers), without the features in them.
  if (t < burst_until_) out.points.clear();
  return true;
}

std::optional<robot::RgbdImage> FaultInjectingRobot::capture_rgbd() {
  std::optional<robot::RgbdImage> image = robot_.capture_rgbd();
  if (image) image->X_WC = faults_.X_rgbd_error * image->X_WC;
  return image;
}

robot::CommandResult FaultInjectingRobot::command_joint_velocity(
    const robot::VectorX& qd) noexcept {
  const bool fits = qd.size() > 0 && qd.size() <= control::kMaxJoints;
  command_finite_ = fits && control::internal::all_finite(qd);
  const robot::CommandResult r = robot_.command_joint_velocity(qd);
  if (fits) qd_cmd_ = qd;
  return r;
}

robot::CommandResult FaultInjectingRobot::command_tool(const robot::ToolCommand& command) {
  cam_out_active_ = false;
  if (command.action == robot::ToolAction::kTurn &&
      command.direction == robot::TurnDirection::kLoosen && command.angle_rad > 0.0) {
    ++loosening_turns_;
    cam_out_watch_ = !cam_out_done_ && loosening_turns_ == faults_.cam_out_turn;
  } else {
    cam_out_watch_ = false;
  }
  return robot_.command_tool(command);
}

robot::ToolStatus FaultInjectingRobot::tool_status() const {
  robot::ToolStatus status = robot_.tool_status();
  if (cam_out_active_) {
    status.activity = robot::ToolActivity::kFailed;
    status.message = "the bit cammed out of the screw head";
    status.bit_engaged = false;
    status.bit_stalled = false;
  }
  return status;
}

void FaultInjectingRobot::step() {
  const double t = robot_.time_s();
  // Stale sensors: freeze what the controller reads.
  if (!stale_done_ && faults_.stale_start_s >= 0.0 && t >= faults_.stale_start_s) {
    stale_done_ = true;
    robot_.read_joint_state(frozen_joints_);
    frozen_wrench_ = robot_.wrist_wrench();
    frozen_time_ = robot_.wrist_wrench_time_s();
    stale_until_ = t + faults_.stale_duration_s;
    events_.push_back(
        {"stale_sensor", t,
         fmt::format("joint state and wrench frozen for {:.2f} s", faults_.stale_duration_s)});
  }
  robot_.step();
  const robot::ToolStatus status = robot_.tool_status();
  // Grasp slip: arm the cell's slip on the chosen grasp; it strikes grasp_slip_after_s after the
  // pads took the part (the cell's own clock for it) and is disarmed then. The injector may see
  // the truth (what the pads hold); the run never does.
  const bool gripper = status.mounted_tool.find("gripper") != std::string::npos;
  const int held_now = robot_.truth().held_component();
  const double now = robot_.time_s();
  if (gripper && held_now >= 0 && held_now != held_) {
    grasp_time_ = now;
    if (held_ < 0) ++grasps_;
    if (!slip_done_ && !slip_armed_ && grasps_ == faults_.grasp_slip_grasp) {
      SimFaults f = base_faults_;
      f.grasp_slip_after_s = faults_.grasp_slip_after_s;
      robot_.set_faults(f);
      slip_armed_ = true;
    }
  }
  if (slip_armed_ && held_now < 0) {
    robot_.set_faults(base_faults_);  // let go before it struck: this grasp does not slip
    slip_armed_ = false;
  }
  if (slip_armed_ && now - grasp_time_ >= faults_.grasp_slip_after_s) {
    robot_.set_faults(base_faults_);
    slip_armed_ = false;
    slip_done_ = true;
    events_.push_back({"grasp_slip", now,
                       fmt::format("the gripper lost its squeeze on component {} {:.2f} s after "
                                   "the grasp",
                                   robot_.component_names()[static_cast<std::size_t>(held_now)],
                                   faults_.grasp_slip_after_s)});
  }
  held_ = held_now;
  // Cam-out: the bit slips off the head part-way through the turn.
  if (cam_out_watch_ && status.bit_engaged && status.bit_angle_rad >= faults_.cam_out_after_rad) {
    cam_out_watch_ = false;
    cam_out_done_ = true;
    (void)robot_.command_tool(robot::tool_command(robot::ToolAction::kDisengage));
    cam_out_active_ = true;
    events_.push_back(
        {"cam_out", robot_.time_s(),
         fmt::format("the bit slipped off the head after {:.2f} rad", status.bit_angle_rad)});
  }
  for (InjectionEvent& e : camera_events_) events_.push_back(std::move(e));
  camera_events_.clear();

  // The monitor sees the truth, not what the faults make of it.
  robot_.read_joint_state(joints_);
  control::SafetySample s;
  s.t = robot_.time_s();
  s.q = joints_.q;
  s.qd = joints_.qd;
  s.qd_cmd = qd_cmd_;
  s.command_finite = command_finite_;
  s.contact_force = robot_.truth().contact_force_n();
  // The data the controller is given is as old as the frozen samples.
  s.data_age = stale() ? s.t - frozen_time_ : 0.0;
  (void)monitor_.check(s);
}

const robot::VectorX& FaultInjectingRobot::joint_positions() const noexcept {
  if (stale()) return frozen_joints_.q;
  // Read through every time: the wrapped robot may have been restored from a snapshot since the
  // last step (a resumed run), and a copy kept from then would give the pose before it.
  robot_.read_joint_state(current_);
  return current_.q;
}

}  // namespace maintbot::sim
