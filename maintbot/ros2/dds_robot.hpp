// robot::RobotInterface over DDS, on ROS 2's wire types (docs/ros2.md): joint state from
// sensor_msgs/JointState on rt/<ns>/joint_states, the wrist wrench from geometry_msgs/
// WrenchStamped, joint velocities out as the std_msgs/Float64MultiArray a ros2_control
// forward_command_controller takes, tool commands as JSON on simple topics. It steps in lockstep
// with a maintbot cell (maintbot serve-cell): step() sends the command, asks for one control
// period and waits for the state of the next step, so a run does not depend on either machine's
// speed.
//
// Faults of the wire: a sample older than (or as old as) the newest already taken is ignored
// (duplicates, reordering); when no state has come one watchdog period after a step was asked
// for, zero velocity is commanded; a cell that stays silent for reply_timeout_s throws
// DeviceError, as does a cell that cannot be found within discovery_timeout_s.
//
// The operator (topic maintbot/operator, std_msgs/String): "pause" stops the arm (zero velocity)
// and holds step() until "resume" (in lockstep simulated time stands still meanwhile); "abort"
// makes the next step() a DeviceError.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/ros2/cell_info.hpp"
#include "maintbot/ros2/wire_options.hpp"

namespace maintbot::ros2 {

class DdsRobot final : public robot::RobotInterface {
 public:
  // Finds the cell on options.ns, takes its CellInfo and its current state.
  explicit DdsRobot(WireOptions options);
  ~DdsRobot() override;
  DdsRobot(const DdsRobot&) = delete;
  DdsRobot& operator=(const DdsRobot&) = delete;

  [[nodiscard]] const CellInfo& cell() const noexcept { return info_; }

  // RobotInterface.
  [[nodiscard]] const robot::Kinematics& kinematics() const noexcept override;
  [[nodiscard]] std::span<const std::string> component_names() const noexcept override;
  [[nodiscard]] const robot::CameraIntrinsics& camera_intrinsics() const noexcept override;
  [[nodiscard]] double control_period_s() const noexcept override;
  [[nodiscard]] double time_s() const noexcept override { return time_s_; }
  void read_joint_state(robot::JointState& out) const override;
  [[nodiscard]] Wrench wrist_wrench() const noexcept override { return wrench_; }
  [[nodiscard]] double wrist_wrench_time_s() const noexcept override { return wrench_time_s_; }
  bool read_camera(robot::CameraFrame& out) const override;
  // No depth frames over the wire yet (docs/ros2.md): nullopt.
  [[nodiscard]] std::optional<robot::RgbdImage> capture_rgbd() override;
  [[nodiscard]] robot::CommandResult command_joint_velocity(
      const robot::VectorX& qd) noexcept override;
  // Sent and answered before it returns (the cell applies it between two steps).
  [[nodiscard]] robot::CommandResult command_tool(const robot::ToolCommand& command) override;
  [[nodiscard]] robot::ToolStatus tool_status() const override { return tool_; }
  void step() override;

  // Ends the session: sends `request` on maintbot/score_request and returns the cell's answer
  // on maintbot/score.
  [[nodiscard]] nlohmann::json request_score(const nlohmann::json& request);

  // Zero-velocity commands the watchdog sent; samples ignored as duplicates or out of order.
  [[nodiscard]] std::uint64_t watchdog_stops() const noexcept;
  [[nodiscard]] std::uint64_t ignored_samples() const noexcept;
  // What the operator said last: paused (until resumed), aborted (for good).
  [[nodiscard]] bool paused_by_operator() const noexcept;
  [[nodiscard]] bool aborted_by_operator() const noexcept;

 protected:
  [[nodiscard]] const robot::VectorX& joint_positions() const noexcept override { return state_.q; }

 private:
  struct Wire;
  // While the operator has paused: zero velocity once, the cell kept waiting, nothing stepped;
  // DeviceError once the operator aborts.
  void hold_while_paused();
  // Takes the complete state of step `step` from the wire (false: not all of it is there).
  [[nodiscard]] bool take_state(std::uint64_t step);

  WireOptions options_;
  std::unique_ptr<Wire> wire_;
  CellInfo info_;
  std::uint64_t step_ = 0;
  double time_s_ = 0.0;
  robot::JointState state_;
  Wrench wrench_ = Wrench::Zero();
  double wrench_time_s_ = 0.0;
  robot::ToolStatus tool_;
  std::string tool_json_;
  robot::CameraFrame camera_;
  bool has_camera_ = false;
  robot::VectorX command_;
  std::uint64_t tool_commands_ = 0;
};

}  // namespace maintbot::ros2
