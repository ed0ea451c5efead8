// A RobotInterface standing in front of another: every call goes through to the inner robot, so a
// decorator (fault injection, a monitor, a test's probe) overrides only what it changes.
#pragma once

#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::robot {

class RobotDecorator : public RobotInterface {
 public:
  // `inner` outlives this.
  explicit RobotDecorator(RobotInterface& inner) : inner_(inner) {}

  [[nodiscard]] const Kinematics& kinematics() const noexcept override {
    return inner_.kinematics();
  }
  [[nodiscard]] std::span<const std::string> component_names() const noexcept override {
    return inner_.component_names();
  }
  [[nodiscard]] const CameraIntrinsics& camera_intrinsics() const noexcept override {
    return inner_.camera_intrinsics();
  }
  [[nodiscard]] double control_period_s() const noexcept override {
    return inner_.control_period_s();
  }
  [[nodiscard]] double time_s() const noexcept override { return inner_.time_s(); }
  void read_joint_state(JointState& out) const override { inner_.read_joint_state(out); }
  [[nodiscard]] Wrench wrist_wrench() const noexcept override { return inner_.wrist_wrench(); }
  [[nodiscard]] double wrist_wrench_time_s() const noexcept override {
    return inner_.wrist_wrench_time_s();
  }
  bool read_camera(CameraFrame& out) const override { return inner_.read_camera(out); }
  [[nodiscard]] std::optional<RgbdImage> capture_rgbd() override { return inner_.capture_rgbd(); }
  [[nodiscard]] CommandResult command_joint_velocity(const VectorX& qd) noexcept override {
    return inner_.command_joint_velocity(qd);
  }
  [[nodiscard]] CommandResult command_tool(const ToolCommand& command) override {
    return inner_.command_tool(command);
  }
  [[nodiscard]] ToolStatus tool_status() const override { return inner_.tool_status(); }
  void step() override { inner_.step(); }

 protected:
  [[nodiscard]] const VectorX& joint_positions() const noexcept override {
    return inner_.joint_positions();
  }

 private:
  RobotInterface& inner_;
};

}  // namespace maintbot::robot
