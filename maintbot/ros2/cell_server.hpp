// A robot cell on the wire (maintbot serve-cell, docs/ros2.md): wraps any RobotInterface (the
// simulated cell) and serves one session to a DdsRobot in lockstep. It publishes the latched
// CellInfo and tf_static, then after every step the ROS 2 state topics (joint_states, the wrist
// wrench, rt/clock; CameraInfo and tf at 20 Hz) and maintbot's cell_step; it steps one control
// period when the step's request and the velocity command it names have arrived, applies tool
// commands between steps and answers each, and ends the session with the score its caller computes.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/ros2/cell_info.hpp"
#include "maintbot/ros2/wire_options.hpp"

namespace maintbot::ros2 {

class CellServer {
 public:
  // `robot` outlives this. Joins the wire at once (the info is latched for a robot coming later).
  CellServer(robot::RobotInterface& robot, const CellInfo& info, const WireOptions& options);
  ~CellServer();
  CellServer(const CellServer&) = delete;
  CellServer& operator=(const CellServer&) = delete;

  // Serves until the robot asks for its score, then answers with score(request) and returns.
  // Waits for the robot's first request up to `first_contact_timeout_s` (<= 0: for ever); once
  // the robot has spoken, silence for options.reply_timeout_s throws DeviceError (robot gone).
  void serve(const std::function<nlohmann::json(const nlohmann::json&)>& score,
             double first_contact_timeout_s = 0.0);

  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }

 private:
  struct Wire;
  void publish_state();

  robot::RobotInterface& robot_;
  WireOptions options_;
  std::unique_ptr<Wire> wire_;
  std::uint64_t steps_ = 0;
  robot::JointState state_;
  robot::CameraFrame camera_;
  std::optional<robot::SerialChain> chain_;  // for the TF frames
  robot::CameraIntrinsics intrinsics_;
  std::uint64_t camera_every_ = 50;  // steps between CameraInfo and TF samples
};

}  // namespace maintbot::ros2
