// A grasp holds by friction alone (issue 17): no weld, no other constraint between the fingers
// and the part. The pads squeeze with the gripper's force limit F; Coulomb friction on two pads
// holds a load of up to 2 mu F along the fingers' faces, and past it the part slides out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "maintbot/sim/detail/mujoco_access.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

using robot::ToolAction;

// The peg of peg_in_hole grasped and lifted 6 cm clear of its hole; returns the robot.
struct LiftedPeg {
  model::Assembly assembly = test::scenario("peg_in_hole");
  SimulatedRobot robot;
  int peg = -1;
  LiftedPeg() : robot(build_cell(assembly, default_arm_mjcf_path()), gripper_config()) {
    peg = robot.truth().component_index("peg");
    const Pose X_WG = robot.truth().component_pose(peg) *
                      assembly.component(static_cast<std::size_t>(peg)).grasps.front().X_CG;
    EXPECT_LT(test::move_tcp(robot, X_WG * Pose(Eigen::Translation3d(0, 0, -0.05)), 3.0), 1e-3);
    EXPECT_LT(test::move_tcp(robot, X_WG, 2.0), 1e-3);
    EXPECT_EQ(robot.command_tool(robot::tool_command(ToolAction::kCloseGripper)),
              robot::CommandResult::kAccepted);
    for (int i = 0; i < 2000 && robot.tool_status().activity == robot::ToolActivity::kBusy; ++i) {
      robot.step();
    }
    EXPECT_EQ(robot.tool_status().activity, robot::ToolActivity::kDone);
    EXPECT_LT(test::move_tcp(robot, Pose(Eigen::Translation3d(0, 0, 0.06)) * X_WG, 3.0), 2e-3);
  }
  static SimConfig gripper_config() {
    SimConfig config;
    config.initial_tool = "gripper";
    return config;
  }
  // The peg's height in the TCP frame (along the fingers' faces: the grasp's axis is vertical).
  [[nodiscard]] double peg_in_tcp_z() const {
    return (robot.tcp_pose().inverse() * robot.truth().component_pose(peg)).translation().z();
  }
};

// Pulling the held peg down along the pads with a force that rises at 40 N/s: it stays put
// (within 0.1 mm) while the load is well under 2 mu F, and slides out at 2 mu F within 20 %.
// mu is the larger of the pad's and the peg's friction (MuJoCo's rule for a geom pair): 1.2;
// F is peg_in_hole's 60 N force limit; 2 mu F = 144 N.
TEST(FrictionGrasp, APartSlipsAtTwiceMuTimesTheGripForce) {
  LiftedPeg lifted;
  SimulatedRobot& robot = lifted.robot;
  ASSERT_EQ(robot.truth().held_component(), lifted.peg);
  const mjModel* m = MujocoAccess::model(robot);
  mjData* d = MujocoAccess::data(robot);
  const int body = mj_name2id(m, mjOBJ_BODY, "c_peg");
  ASSERT_GE(body, 0);
  const double weight = m->body_mass[body] * 9.81;
  const double grip = lifted.assembly.tools().front().grip_force;
  ASSERT_DOUBLE_EQ(grip, 60.0);
  const double holding = 2.0 * 1.2 * grip;

  const double z0 = lifted.peg_in_tcp_z();
  double slip_load = -1.0;
  double max_creep_at_half = 0.0;
  for (int i = 0; i < 6000 && slip_load < 0.0; ++i) {
    const double pull = 40.0 * i * robot.control_period_s();
    d->xfrc_applied[6 * body + 2] = -pull;
    robot.step();
    const double moved = std::abs(lifted.peg_in_tcp_z() - z0);
    if (pull + weight < 0.5 * holding) max_creep_at_half = std::max(max_creep_at_half, moved);
    if (moved > 0.002) slip_load = pull + weight;
  }
  d->xfrc_applied[6 * body + 2] = 0.0;
  EXPECT_LT(max_creep_at_half, 1e-4);
  ASSERT_GT(slip_load, 0.0) << "the peg never slipped";
  EXPECT_NEAR(slip_load, holding, 0.2 * holding);
  RecordProperty("slip_load_N", std::to_string(slip_load));
}

// The held peg hangs 5 s in the air with no slip beyond 0.05 mm (the noslip solver's job: with
// pyramidal or elliptic cones alone a part creeps millimetres in a few seconds).
TEST(FrictionGrasp, AHeldPartDoesNotCreep) {
  LiftedPeg lifted;
  const double z0 = lifted.peg_in_tcp_z();
  lifted.robot.run_for(5.0);
  EXPECT_LT(std::abs(lifted.peg_in_tcp_z() - z0), 5e-5);
  EXPECT_EQ(lifted.robot.truth().held_component(), lifted.peg);
}

// The grip's sensors: closed on the peg the fingers stop at its diameter with the full squeeze;
// closed on nothing they meet (opening under 2 mm) with the same effort; opened, no effort.
TEST(FrictionGrasp, TheGripperReportsWidthAndSqueeze) {
  LiftedPeg lifted;
  SimulatedRobot& robot = lifted.robot;
  const double diameter = 2.0 * lifted.assembly.component(static_cast<std::size_t>(lifted.peg))
                                    .shape.radius;
  EXPECT_NEAR(robot.tool_status().gripper_opening_m, diameter, 0.001);
  EXPECT_NEAR(robot.tool_status().gripper_force_n, 60.0, 1.0);
  ASSERT_EQ(robot.command_tool(robot::tool_command(ToolAction::kOpenGripper)),
            robot::CommandResult::kAccepted);
  robot.run_for(1.0);
  EXPECT_EQ(robot.truth().held_component(), -1);
  EXPECT_LT(robot.tool_status().gripper_force_n, 1.0);
  ASSERT_EQ(robot.command_tool(robot::tool_command(ToolAction::kCloseGripper)),
            robot::CommandResult::kAccepted);
  robot.run_for(1.0);
  EXPECT_EQ(robot.tool_status().activity, robot::ToolActivity::kDone);
  EXPECT_LT(robot.tool_status().gripper_opening_m, 0.002);
  EXPECT_NEAR(robot.tool_status().gripper_force_n, 60.0, 1.0);
}

}  // namespace
}  // namespace maintbot::sim
