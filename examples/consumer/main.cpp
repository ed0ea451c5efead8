// Uses maintbot as a library: plans the valve exchange from the installed scenario, then runs one
// skill primitive (a rough positioning of the TCP) through maintbot's executor and switching
// controller on a RobotInterface of its own: an ideal kinematic arm that follows its joint
// velocity commands exactly, the simplest stand-in for a user's robot driver.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "maintbot/execution/profile.hpp"
#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/skills/world_state.hpp"

namespace {

using namespace maintbot;

// Joint positions integrate the commanded velocities, one control period per step; no sensors
// beyond the joints (the wrench is zero, the camera sees nothing, there are no tools).
class KinematicArm final : public robot::RobotInterface {
 public:
  KinematicArm(robot::SerialChain chain, std::vector<std::string> components, robot::VectorX q0)
      : chain_(std::move(chain)),
        components_(std::move(components)),
        q_(std::move(q0)),
        qd_(robot::VectorX::Zero(q_.size())) {}

  const robot::Kinematics& kinematics() const noexcept override { return chain_; }
  std::span<const std::string> component_names() const noexcept override { return components_; }
  const robot::CameraIntrinsics& camera_intrinsics() const noexcept override { return camera_; }
  double control_period_s() const noexcept override { return 0.001; }
  double time_s() const noexcept override { return t_; }
  void read_joint_state(robot::JointState& out) const override {
    out.time_s = t_;
    out.q = q_;
    out.qd = qd_;
    out.tau = robot::VectorX::Zero(q_.size());
  }
  Wrench wrist_wrench() const noexcept override { return Wrench::Zero(); }
  bool read_camera(robot::CameraFrame&) const override { return false; }
  std::optional<robot::RgbdImage> capture_rgbd() override { return std::nullopt; }
  robot::CommandResult command_joint_velocity(const robot::VectorX& qd) noexcept override {
    if (qd.size() != q_.size() || !qd.allFinite()) return robot::CommandResult::kRejected;
    qd_ = qd;
    return robot::CommandResult::kAccepted;
  }
  robot::CommandResult command_tool(const robot::ToolCommand&) override {
    return robot::CommandResult::kRejected;  // no tools on this arm
  }
  robot::ToolStatus tool_status() const override { return {}; }
  void step() override {
    q_ += qd_ * control_period_s();
    t_ += control_period_s();
  }

 protected:
  const robot::VectorX& joint_positions() const noexcept override { return q_; }

 private:
  robot::SerialChain chain_;
  std::vector<std::string> components_;
  robot::CameraIntrinsics camera_;
  robot::VectorX q_;
  robot::VectorX qd_;
  double t_ = 0.0;
};

}  // namespace

int main() {
  const std::filesystem::path data = CONSUMER_DATA_DIR;
  const model::Assembly valve = model::load_assembly(data / "scenarios/valve/assembly.yaml");
  const planning::TaskPlan plan = execution::plan_task(valve, {}, {});
  if (!plan.complete()) {
    std::fprintf(stderr, "the valve could not be planned\n");
    return 1;
  }
  std::printf("valve: %zu manipulation primitives to take it apart, %zu to put it together\n",
              plan.disassembly.steps.size(), plan.assembly.steps.size());

  robot::SerialChain chain = sim::load_arm_kinematics((data / "robots/lwa4p/lwa4p.xml").string());
  std::vector<std::string> names;
  for (const model::Component& c : valve.components()) names.push_back(c.name);
  robot::VectorX q0(6);
  q0 << 0.0, 0.6, 1.2, 0.0, 1.0, 0.0;  // an elbow-up pose in front of the base
  KinematicArm arm(std::move(chain), names, q0);

  const std::vector<Pose> no_tools(valve.tools().size(), Pose::Identity());
  execution::RobotExecutor executor(valve, arm, execution::make_profile("fast"), no_tools);
  const Pose X_WT0 = arm.tcp_pose();
  skills::SkillPrimitive ap;
  ap.kind = skills::ApKind::kRoughPos;
  ap.name = "roughPos";
  ap.hm.frame = skills::TaskFrame::kWorld;
  ap.hm.control = skills::all_axes(skills::ControlMode::kPos);
  ap.hm.X_WG = X_WT0;
  ap.hm.X_WG.translation() += Vector3(0.05, -0.04, -0.03);
  ap.lambda.success.push_back({skills::PredicateKind::kPoseReached, 2, 0.0, 0.001, 0.01});
  ap.lambda.timeout = 20.0;
  const skills::WorldState world = skills::WorldState::nominal(valve, X_WT0);
  const skills::ApResult result = executor.execute(ap, world);
  const double error = (arm.tcp_pose().translation() - ap.hm.X_WG.translation()).norm();
  const bool ok = result.outcome == skills::ApOutcome::kSuccess && error < 0.002;
  std::printf("roughPos on the consumer's robot: %s, %.2f mm from the goal after %.2f s\n",
              ok ? "success" : "FAILED", 1e3 * error, arm.time_s());
  return ok ? 0 : 1;
}
