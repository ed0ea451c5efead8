// Run-time fault injection and safety monitoring around a SimulatedRobot (issue 9). The faults
// that the cell models physically come in through SimFaults when the robot is built (F/T noise,
// bias and spikes, camera noise and random frame drops, a thread's friction: a stuck screw); the
// ones that happen at a moment of the task are injected here, at the robot interface, once each:
// a grasp that slips, a burst of frames without features, a screwdriver bit that cams out of the
// head, sensor data that freezes. Every simulated step the safety monitor is handed the ground
// truth (measured joints, the command in force, the true contact force, the age of the data the
// controller reads).
#pragma once

#include <string>
#include <vector>

#include "maintbot/control/safety_monitor.hpp"
#include "maintbot/robot/robot_decorator.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::sim {

struct TimedFaults {
  // The grasp_slip_grasp-th grasp of a part by the gripper (1-based; 0: none) slips
  // grasp_slip_after_s after the part was caught.
  int grasp_slip_grasp = 0;
  double grasp_slip_after_s = 0.5;
  // The first camera frame read at or after feature_loss_start_s (robot time; < 0: none) starts a
  // burst of feature_loss_duration_s in which frames arrive without any marker in them.
  double feature_loss_start_s = -1.0;
  double feature_loss_duration_s = 2.5;
  // In the cam_out_turn-th loosening turn of the screwdriver (1-based; 0: none), once the bit has
  // turned cam_out_after_rad, it slips off the head: the turn stops, the screw stays where it is.
  int cam_out_turn = 0;
  double cam_out_after_rad = 3.0;
  // From the first step at or after stale_start_s (< 0: none) the joint state and the wrench the
  // robot reports freeze for stale_duration_s (a stalled fieldbus).
  double stale_start_s = -1.0;
  double stale_duration_s = 0.5;
  // The RGB-D frames' camera pose reported as X_rgbd_error * the true one (a mis-registered work
  // piece, localization_error: everything perceived from the frames moves with it); identity:
  // none. The survey's frames get it from the trial; these are the frames taken during the run.
  Pose X_rgbd_error = Pose::Identity();
};

// One fault as it actually happened.
struct InjectionEvent {
  std::string fault;  // grasp_slip | feature_loss | cam_out | stale_sensor
  double t = 0.0;     // robot time, s
  std::string detail;
};

class FaultInjectingRobot final : public robot::RobotDecorator {
 public:
  // `robot` outlives this. Throws InputError for invalid monitor limits.
  // `built_with` are the SimFaults `robot` was built with (the slip arms and disarms on them).
  FaultInjectingRobot(SimulatedRobot& robot, SimFaults built_with, TimedFaults faults,
                      const control::SafetyMonitorLimits& monitor_limits);

  // What the faults change; the rest goes straight through (robot::RobotDecorator).
  void read_joint_state(robot::JointState& out) const override;
  [[nodiscard]] Wrench wrist_wrench() const noexcept override;
  [[nodiscard]] double wrist_wrench_time_s() const noexcept override;
  bool read_camera(robot::CameraFrame& out) const override;
  [[nodiscard]] std::optional<robot::RgbdImage> capture_rgbd() override;
  [[nodiscard]] robot::CommandResult command_joint_velocity(
      const robot::VectorX& qd) noexcept override;
  [[nodiscard]] robot::CommandResult command_tool(const robot::ToolCommand& command) override;
  [[nodiscard]] robot::ToolStatus tool_status() const override;
  void step() override;

  [[nodiscard]] const std::vector<InjectionEvent>& events() const noexcept { return events_; }
  [[nodiscard]] const control::SafetyReport& safety() const noexcept { return monitor_.report(); }

 protected:
  [[nodiscard]] const robot::VectorX& joint_positions() const noexcept override;

 private:
  [[nodiscard]] bool stale() const noexcept;

  SimulatedRobot& robot_;
  TimedFaults faults_;
  SimFaults base_faults_;
  control::SafetyMonitor monitor_;
  std::vector<InjectionEvent> events_;
  // Grasp slip.
  int grasps_ = 0;
  int held_ = -1;
  double grasp_time_ = 0.0;  // when the pads took the part now held
  bool slip_armed_ = false;
  bool slip_done_ = false;
  // Feature loss.
  mutable double burst_until_ = -1.0;
  mutable bool burst_done_ = false;
  mutable std::vector<InjectionEvent> camera_events_;  // from the const read_camera
  // Cam-out.
  int loosening_turns_ = 0;
  bool cam_out_watch_ = false;
  bool cam_out_active_ = false;  // reported until the next tool command
  bool cam_out_done_ = false;
  // Stale sensors.
  double stale_until_ = -1.0;
  bool stale_done_ = false;
  robot::JointState frozen_joints_;
  Wrench frozen_wrench_ = Wrench::Zero();
  double frozen_time_ = 0.0;
  // The command in force, for the monitor.
  control::JointVector qd_cmd_ = control::JointVector::Zero(control::kNumJoints);
  bool command_finite_ = true;
  robot::JointState joints_;
  mutable robot::JointState current_;  // joint_positions() reads through into it
};

}  // namespace maintbot::sim
