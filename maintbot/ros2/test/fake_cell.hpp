// A kinematic two-joint arm behind robot::RobotInterface for the wire tests: q integrates the
// commanded velocity exactly (q += qd dt), the wrench is a known function of time, the tool
// records its commands. step() can be held, to make the state go stale on the wire.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::ros2::testing {

inline robot::SerialChain two_joint_chain() {
  std::vector<robot::ChainJoint> joints(2);
  joints[0].name = "j1";
  joints[1].name = "j2";
  joints[1].X_PJ.translation() = Vector3(0.35, 0.0, 0.0);
  robot::JointLimits limits{robot::VectorX::Constant(2, -3.0), robot::VectorX::Constant(2, 3.0),
                            robot::VectorX::Constant(2, 2.0), robot::VectorX::Constant(2, 50.0)};
  Pose X_LF = Pose::Identity();
  X_LF.translation() = Vector3(0.305, 0.0, 0.0);
  return robot::SerialChain(Pose::Identity(), std::move(joints), std::move(limits), X_LF,
                            Pose::Identity(), Pose::Identity());
}

class FakeArm final : public robot::RobotInterface {
 public:
  FakeArm() : chain_(two_joint_chain()) {
    q_ = robot::VectorX::Zero(2);
    qd_ = robot::VectorX::Zero(2);
    names_ = {"peg", "block"};
    intrinsics_ = {500.0, 500.0, 320.0, 240.0, 640, 480};
  }
  const robot::Kinematics& kinematics() const noexcept override { return chain_; }
  std::span<const std::string> component_names() const noexcept override { return names_; }
  const robot::CameraIntrinsics& camera_intrinsics() const noexcept override { return intrinsics_; }
  double control_period_s() const noexcept override { return kDt; }
  double time_s() const noexcept override { return t_; }
  void read_joint_state(robot::JointState& out) const override {
    out.time_s = t_;
    out.q = q_;
    out.qd = qd_;
    out.tau = 2.0 * qd_;
  }
  // F_z = 10 N + t N/s, sampled every step.
  Wrench wrist_wrench() const noexcept override {
    Wrench F = Wrench::Zero();
    F[2] = 10.0 + t_;
    F[3] = -0.5;
    return F;
  }
  bool read_camera(robot::CameraFrame& out) const override {
    out.time_s = t_;
    out.sequence = steps_;
    out.X_WC = Pose::Identity();
    out.X_WC.translation() = Vector3(0.1, 0.2, 0.3);
    out.points = {{1, 2, Eigen::Vector2d(100.5, 200.25), 0.4}};
    return true;
  }
  std::optional<robot::RgbdImage> capture_rgbd() override { return std::nullopt; }
  robot::CommandResult command_joint_velocity(const robot::VectorX& qd) noexcept override {
    if (qd.size() != 2 || !qd.allFinite()) return robot::CommandResult::kRejected;
    qd_ = qd;
    return robot::CommandResult::kAccepted;
  }
  robot::CommandResult command_tool(const robot::ToolCommand& command) override {
    if (command.action != robot::ToolAction::kAttach) return robot::CommandResult::kRejected;
    status_.mounted_tool = command.tool;
    status_.X_FT.translation() = Vector3(0.0, 0.0, 0.12);
    status_.activity = robot::ToolActivity::kDone;
    return robot::CommandResult::kAccepted;
  }
  robot::ToolStatus tool_status() const override { return status_; }
  void step() override {
    while (hold.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    q_ += qd_ * kDt;
    t_ += kDt;
    ++steps_;
  }

  static constexpr double kDt = 0.001;
  std::atomic<bool> hold{false};
  const robot::VectorX& q() const { return q_; }

 protected:
  const robot::VectorX& joint_positions() const noexcept override { return q_; }

 private:
  robot::SerialChain chain_;
  std::vector<std::string> names_;
  robot::CameraIntrinsics intrinsics_;
  robot::VectorX q_, qd_;
  double t_ = 0.0;
  std::uint64_t steps_ = 0;
  robot::ToolStatus status_;
};

}  // namespace maintbot::ros2::testing
