// Drives the simulated valve cell by direct commands: fetch the screwdriver from the rack (tool
// change), put the bit on screw_1, unscrew it until the thread runs out while the arm follows the
// screw out, lift it away on the bit, and print what happened. Motions are joint-space moves to
// damped least-squares IK goals and Cartesian twists through the Jacobian, computed here on the
// robot::Kinematics the interface exposes (the control module does this properly).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace {

using maintbot::Pose;
using maintbot::Vector3;
namespace robot = maintbot::robot;
namespace sim = maintbot::sim;

robot::VectorX solve_ik(const robot::Kinematics& kin, const Pose& X_LT, const Pose& X_WG,
                        robot::VectorX q) {
  q[0] = std::atan2(X_WG.translation().y(), X_WG.translation().x());
  return robot::solve_ik(
             kin, X_LT, q, [&](const Pose& X) { return maintbot::pose_error(X, X_WG); },
             [](const maintbot::Vector6& e) { return e.norm() < 1e-10; },
             {.max_iterations = 200, .damping_squared = 1e-6})
      .q;
}

void move_tcp(sim::SimulatedRobot& arm, const Pose& X_WG, double seconds) {
  const robot::Kinematics& kin = arm.kinematics();
  const Pose X_LT = kin.frame_on_last_link(robot::ArmFrame::kFlange) * arm.tool_status().X_FT;
  const robot::VectorX q_goal = solve_ik(kin, X_LT, X_WG, arm.layout().q_home);
  robot::JointState js;
  for (int i = 0; i < static_cast<int>(seconds / arm.control_period_s()); ++i) {
    arm.read_joint_state(js);
    (void)arm.command_joint_velocity((5.0 * (q_goal - js.q)).cwiseMax(-1.5).cwiseMin(1.5));
    arm.step();
  }
  (void)arm.command_joint_velocity(robot::VectorX::Zero(6));
}

void twist_tcp(sim::SimulatedRobot& arm, const maintbot::Twist& V_WT) {
  robot::Matrix6X J(6, 6);
  arm.tcp_jacobian(J);
  (void)arm.command_joint_velocity(J.colPivHouseholderQr().solve(V_WT));
}

Pose down_at(const Vector3& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(std::numbers::pi, Vector3::UnitX()).toRotationMatrix();
  X.translation() = p;
  return X;
}

}  // namespace

int main() {
  const auto assembly =
      maintbot::model::load_assembly(maintbot::data_dir() / "scenarios" / "valve" / "assembly.yaml");
  sim::SimulatedRobot arm(sim::build_cell(assembly, sim::default_arm_mjcf_path()));

  // Tool change: flange face onto the screwdriver's coupling, couple, lift out of the rack.
  const sim::ToolLayout& driver = arm.layout().tools[1];
  const Pose X_WK = driver.X_WR * driver.X_KT.inverse();
  move_tcp(arm, Pose(Eigen::Translation3d(0, 0, 0.05)) * X_WK, 3.0);
  move_tcp(arm, X_WK, 1.5);
  if (arm.command_tool(robot::tool_command(robot::ToolAction::kAttach, driver.name)) !=
      robot::CommandResult::kAccepted) {
    std::fprintf(stderr, "attach failed: %s\n", arm.tool_status().message.c_str());
    return 1;
  }
  move_tcp(arm, Pose(Eigen::Translation3d(0, 0, 0.08)) * driver.X_WR, 1.5);
  std::printf("t=%.2f s  mounted %s\n", arm.time_s(), arm.tool_status().mounted_tool.c_str());

  // Bit onto the head of screw_1, pressed 2 mm into its spring.
  const int screw = arm.truth().component_index("screw_1");
  const Vector3 p_head = arm.truth().component_pose(screw) * Vector3(0, 0, 0.031);
  move_tcp(arm, down_at(p_head + Vector3(0, 0, 0.03)), 3.0);
  move_tcp(arm, down_at(p_head - Vector3(0, 0, 0.002)), 1.5);

  // Unscrew: loosen at 20 rad/s with a 3 N m clutch, following the screw out by one pitch a turn.
  robot::ToolCommand turn = robot::tool_command(robot::ToolAction::kTurn);
  turn.speed_rad_s = 20.0;
  turn.torque_limit_nm = 3.0;
  (void)arm.command_tool(turn);
  const double pitch = arm.layout().components[static_cast<std::size_t>(screw)].thread->pitch_m;
  while (arm.truth().thread_engaged(screw) && arm.time_s() < 60.0) {
    twist_tcp(
        arm, (maintbot::Twist() << 0, 0, pitch * turn.speed_rad_s / (2 * std::numbers::pi), 0, 0, 0)
                 .finished());
    arm.step();
  }
  (void)arm.command_tool(robot::tool_command(robot::ToolAction::kStopTurn));
  std::printf("t=%.2f s  thread run out after %.2f turns, %.2f mm travel\n", arm.time_s(),
              arm.truth().thread_turn_rad(screw) / (2 * std::numbers::pi),
              1e3 * arm.truth().thread_travel_m(screw));

  // Lift the screw away on the bit.
  for (int i = 0; i < 1000; ++i) {
    twist_tcp(arm, (maintbot::Twist() << 0, 0, 0.05, 0, 0, 0).finished());
    arm.step();
  }
  (void)arm.command_joint_velocity(robot::VectorX::Zero(6));
  arm.run_for(0.2);
  const Vector3 p = arm.truth().component_pose(screw).translation();
  std::printf("t=%.2f s  screw_1 on the bit at (%.3f, %.3f, %.3f) m, held=%d, F/T z %.2f N\n",
              arm.time_s(), p.x(), p.y(), p.z(), arm.truth().held_component() == screw,
              arm.wrist_wrench().z());
  return arm.truth().held_component() == screw ? 0 : 1;
}
