#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "maintbot/core/units.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

using robot::ToolAction;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

using test::put_bit_on_head;
using test::valve_with_screwdriver;

// The thread couples rotation and advance: turning the screw out must lift it by one pitch a turn
// (0.7 mm, assembly.yaml), within 3 % (a joint equality is a soft constraint; DESIGN.md measured
// 0.792 mm for 0.8 mm unloaded).
TEST(Screw, AdvancesOnePitchPerTurn) {
  SimulatedRobot robot = valve_with_screwdriver();
  const int screw = robot.truth().component_index("screw_1");
  ASSERT_TRUE(put_bit_on_head(robot, screw, 0.002, Vector3::Zero()));
  robot::ToolCommand turn = robot::tool_command(ToolAction::kTurn);
  turn.direction = robot::TurnDirection::kLoosen;
  turn.speed_rad_s = 6.0;
  turn.torque_limit_nm = 3.0;
  turn.angle_rad = 2.0 * kTwoPi;
  ASSERT_EQ(robot.command_tool(turn), robot::CommandResult::kAccepted);
  // The slope over the second turn: the bit's constant axial push compresses the soft thread
  // equality by a fixed amount once while the turn starts, which is not part of the pitch.
  double rz_half = 0.0;
  double tz_half = 0.0;
  for (int i = 0; i < 4000 && robot.tool_status().activity == robot::ToolActivity::kBusy; ++i) {
    robot.step();
    if (rz_half == 0.0 && robot.truth().thread_turn_rad(screw) >= kTwoPi) {
      rz_half = robot.truth().thread_turn_rad(screw);
      tz_half = robot.truth().thread_travel_m(screw);
    }
  }
  ASSERT_TRUE(robot.tool_status().bit_engaged);
  ASSERT_EQ(robot.tool_status().activity, robot::ToolActivity::kDone)
      << robot.tool_status().message;
  const double turns = robot.truth().thread_turn_rad(screw) / kTwoPi;
  const double per_turn =
      (robot.truth().thread_travel_m(screw) - tz_half) / (robot.truth().thread_turn_rad(screw) - rz_half) * kTwoPi;
  EXPECT_NEAR(turns, 2.0, 0.05);
  EXPECT_NEAR(per_turn, 0.0007, 0.03 * 0.0007);
  EXPECT_TRUE(robot.truth().thread_engaged(screw));
  const double travel = per_turn * turns;
  RecordProperty("advance_per_turn_mm", std::to_string(1e3 * travel / turns));
}

// Fault hook: a seized screw (thread friction 5 N m) cannot be loosened with the 3 N m clutch:
// the bit stalls at its limit, the command fails and the screw has not moved.
TEST(Screw, SeizedScrewStallsTheClutchAndFails) {
  SimFaults faults;
  faults.thread_friction_nm = {{"screw_1", 5.0}};
  SimulatedRobot robot = valve_with_screwdriver(faults);
  const int screw = robot.truth().component_index("screw_1");
  ASSERT_TRUE(put_bit_on_head(robot, screw, 0.002, Vector3::Zero()));
  robot::ToolCommand turn = robot::tool_command(ToolAction::kTurn);
  turn.torque_limit_nm = 3.0;
  ASSERT_EQ(robot.command_tool(turn), robot::CommandResult::kAccepted);
  for (int i = 0; i < 2000 && robot.tool_status().activity == robot::ToolActivity::kBusy; ++i) {
    robot.step();
  }
  EXPECT_EQ(robot.tool_status().activity, robot::ToolActivity::kFailed);
  EXPECT_TRUE(robot.tool_status().bit_stalled);
  EXPECT_LT(std::abs(robot.truth().thread_turn_rad(screw)), 0.05);
}

// The bit only engages when aligned: 2 mm off the head's axis (tolerance 1 mm) it spins freely.
TEST(Screw, MisalignedBitDoesNotEngage) {
  SimulatedRobot robot = valve_with_screwdriver();
  const int screw = robot.truth().component_index("screw_1");
  ASSERT_TRUE(put_bit_on_head(robot, screw, 0.0, Vector3(0.002, 0, 0)));
  robot::ToolCommand turn = robot::tool_command(ToolAction::kTurn);
  turn.angle_rad = kTwoPi;
  ASSERT_EQ(robot.command_tool(turn), robot::CommandResult::kAccepted);
  robot.run_for(1.0);
  EXPECT_FALSE(robot.tool_status().bit_engaged);
  EXPECT_LT(std::abs(robot.truth().thread_turn_rad(screw)), 0.05);
}

// Unscrewing all the way: with the arm following the screw out at pitch * omega / 2pi, the thread
// runs out after thread_length / pitch turns, the screw is free and comes away on the bit.
TEST(Screw, RunsOutOfTheThreadAndComesAwayOnTheBit) {
  SimulatedRobot robot = valve_with_screwdriver();
  const int screw = robot.truth().component_index("screw_1");
  ASSERT_TRUE(put_bit_on_head(robot, screw, 0.002, Vector3::Zero()));
  robot::ToolCommand turn = robot::tool_command(ToolAction::kTurn);
  turn.speed_rad_s = 20.0;
  turn.torque_limit_nm = 3.0;
  ASSERT_EQ(robot.command_tool(turn), robot::CommandResult::kAccepted);
  const double follow = 0.0007 * turn.speed_rad_s / kTwoPi;
  for (int i = 0; i < 8000 && robot.truth().thread_engaged(screw); ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, follow, 0, 0, 0).finished());
    robot.step();
  }
  EXPECT_FALSE(robot.truth().thread_engaged(screw));
  ASSERT_EQ(robot.command_tool(robot::tool_command(ToolAction::kStopTurn)),
            robot::CommandResult::kAccepted);
  const double z0 = robot.truth().component_pose(screw).translation().z();
  for (int i = 0; i < 1000; ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, 0.05, 0, 0, 0).finished());
    robot.step();
  }
  (void)robot.command_joint_velocity(robot::VectorX::Zero(6));
  EXPECT_GT(robot.truth().component_pose(screw).translation().z() - z0, 0.04);
  EXPECT_EQ(robot.truth().held_component(), screw);
}

// Screwing back in: a screw that came out on the bit and is brought back 1 mm off its hole's
// axis rests on the entry and catches its thread there (the chamfer centres it within 1.5 mm);
// turned in, it is drawn onto the axis and stops on its seat, where the clutch stalls: tightening,
// that is the tool's success. Before, it fell through the entry uncaught, and once caught it
// turned on past its seat at full speed.
TEST(Screw, BroughtBackOnTheBitCatchesAtTheEntryAndStopsOnItsSeat) {
  SimulatedRobot robot = valve_with_screwdriver();
  const int screw = robot.truth().component_index("screw_1");
  const Pose X_seated = robot.truth().component_pose(screw);
  ASSERT_TRUE(put_bit_on_head(robot, screw, 0.002, Vector3::Zero()));
  robot::ToolCommand out = robot::tool_command(ToolAction::kTurn);
  out.speed_rad_s = 20.0;
  out.torque_limit_nm = 3.0;
  ASSERT_EQ(robot.command_tool(out), robot::CommandResult::kAccepted);
  const double pitch = 0.0007;
  const double follow = pitch * out.speed_rad_s / kTwoPi;
  for (int i = 0; i < 8000 && robot.truth().thread_engaged(screw); ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, follow, 0, 0, 0).finished());
    robot.step();
  }
  ASSERT_FALSE(robot.truth().thread_engaged(screw));
  ASSERT_EQ(robot.command_tool(robot::tool_command(ToolAction::kStopTurn)),
            robot::CommandResult::kAccepted);
  // Up 10 mm clear of the entry, 1 mm across, and down until the thread has it.
  const auto move = [&](const Vector3& v, int steps) {
    for (int i = 0; i < steps; ++i) {
      test::command_tcp_twist(robot, (Twist() << v, 0, 0, 0).finished());
      robot.step();
    }
  };
  move(Vector3(0, 0, 0.02), 500);
  // Across to 1 mm off the axis in x, from wherever the bit has carried the screw (the arm's
  // follow-out leaves it a few tenths off already).
  const Vector3 drift = robot.truth().component_pose(screw).translation() - X_seated.translation();
  move(Vector3(0.001 - drift.x(), -drift.y(), 0) / 0.5, 500);
  ASSERT_FALSE(robot.truth().thread_engaged(screw));
  const Vector3 off = robot.truth().component_pose(screw).translation() - X_seated.translation();
  EXPECT_NEAR(off.x(), 0.001, 3e-4);
  for (int i = 0; i < 3000 && !robot.truth().thread_engaged(screw); ++i) move(Vector3(0, 0, -0.01), 1);
  ASSERT_TRUE(robot.truth().thread_engaged(screw));
  EXPECT_EQ(robot.truth().held_component(), screw);
  // Caught at the entry, not at the seat: most of the thread is still to go.
  EXPECT_GT(robot.truth().thread_travel_m(screw), 0.006);
  robot::ToolCommand in = robot::tool_command(ToolAction::kTurn);
  in.direction = robot::TurnDirection::kTighten;
  in.speed_rad_s = 20.0;
  in.torque_limit_nm = 2.4;
  ASSERT_EQ(robot.command_tool(in), robot::CommandResult::kAccepted);
  for (int i = 0; i < 12000 && robot.tool_status().activity == robot::ToolActivity::kBusy; ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, -follow, 0, 0, 0).finished());
    robot.step();
  }
  (void)robot.command_joint_velocity(robot::VectorX::Zero(6));
  EXPECT_EQ(robot.tool_status().activity, robot::ToolActivity::kDone)
      << robot.tool_status().message;
  EXPECT_TRUE(robot.tool_status().bit_stalled);
  EXPECT_TRUE(robot.truth().thread_engaged(screw));
  // On its seat (the 8 mm thread turned all the way in, not past it) and on its axis.
  const Vector3 d = robot.truth().component_pose(screw).translation() - X_seated.translation();
  EXPECT_NEAR(d.z(), 0.0, 2e-4);
  EXPECT_LT(d.head<2>().norm(), 1e-4);
}

// Peg in hole (0.4 mm diametral clearance, 40 mm deep): grasp the peg, pull it out, then a
// force-guarded descent (stop at 15 N of contact force) inserts it to the hole bottom within
// 1 mm; tilted by 4 degrees the same descent jams near the entry: with clearance c and tilt theta
// a rigid peg wedges after about c / sin(theta) = 5.7 mm.
class PegInHole : public ::testing::Test {
 protected:
  // Returns how deep the peg's bottom went below the block's top.
  static double insert(double tilt_deg) {
    const model::Assembly assembly = test::scenario("peg_in_hole");
    SimConfig config;
    config.initial_tool = "gripper";
    SimulatedRobot robot(build_cell(assembly, default_arm_mjcf_path()), config);
    const int peg = robot.truth().component_index("peg");
    const Pose X_WP0 = robot.truth().component_pose(peg);
    Pose X_WG;
    EXPECT_TRUE(test::grasp_peg_in_its_bore(robot, assembly, X_WG));
    // Out of the hole, then above it tilted about the world x axis through the peg's bottom.
    const Vector3 up(0, 0, 0.06);
    EXPECT_LT(test::move_tcp(robot, Pose(Eigen::Translation3d(up)) * X_WG, 3.0), 2e-3);
    const Vector3 p_bottom = X_WP0 * Vector3(0, 0, -0.04) + up;
    Pose tilt = Pose::Identity();
    tilt.linear() = Eigen::AngleAxisd(deg_to_rad(tilt_deg), Vector3::UnitX()).toRotationMatrix();
    const Pose X_WGt = Pose(Eigen::Translation3d(p_bottom)) * tilt *
                       Pose(Eigen::Translation3d(-p_bottom)) * Pose(Eigen::Translation3d(up)) *
                       X_WG;
    EXPECT_LT(test::move_tcp(robot, X_WGt, 3.0), 2e-3);
    robot.run_for(0.3);
    const Vector3 f0 = test::force_W(robot);
    for (int i = 0; i < 6000; ++i) {
      if ((test::force_W(robot) - f0).norm() > 15.0) break;
      test::command_tcp_twist(robot, (Twist() << 0, 0, -0.02, 0, 0, 0).finished());
      robot.step();
    }
    (void)robot.command_joint_velocity(robot::VectorX::Zero(6));
    const Pose X_WP = robot.truth().component_pose(peg);
    const double block_top = 0.06;
    return block_top - (X_WP * Vector3(0, 0, -0.04)).z();
  }
};

TEST_F(PegInHole, GuardedDescentInsertsWithTheDesignedClearance) {
  const double depth = insert(0.0);
  EXPECT_NEAR(depth, 0.04, 0.001);
  RecordProperty("depth_mm", std::to_string(depth * 1e3));
}

TEST_F(PegInHole, JamsWhenTiltedByFourDegrees) {
  const double depth = insert(4.0);
  EXPECT_LT(depth, 0.015);
  EXPECT_GT(depth, 0.0);
  RecordProperty("depth_mm", std::to_string(depth * 1e3));
}

// A peg resting in its bore with nothing touching it keeps its turn about its axis. MuJoCo meets
// the cylinder and the bore's floor in one wandering contact point; without torsional friction the
// peg had turned 63 deg after 20 s with the arm at rest, and fine positioning, which servos on the
// peg's markers, chased them (peg_in_hole seed 3 with planned transfers). The friction a flat end
// face has holds it: the turn must stay below 0.5 deg (0.02 deg measured), the axis where it was.
TEST(PegAtRest, DoesNotTurnInItsBore) {
  SimulatedRobot robot(test::scenario_cell("peg_in_hole"));
  const int peg = robot.truth().component_index("peg");
  const Pose X_WP0 = robot.truth().component_pose(peg);
  robot.run_for(20.0);
  const Pose X_WP = robot.truth().component_pose(peg);
  const double turn_deg =
      rad_to_deg(Eigen::AngleAxisd(X_WP0.linear().transpose() * X_WP.linear()).angle());
  EXPECT_LT(turn_deg, 0.5);
  EXPECT_LT((X_WP.translation() - X_WP0.translation()).norm(), 1e-4);
  RecordProperty("turn_deg", std::to_string(turn_deg));
}

// The valve's cell with the gripper closed on the hose's sleeve where it stands in its port.
struct HoseInHand {
  model::Assembly assembly = test::scenario("valve");
  SimulatedRobot robot{build_cell(assembly, default_arm_mjcf_path()), gripper_config()};
  int hose = robot.truth().component_index("hose");
  Pose X_WG = robot.truth().component_pose(hose) *
              assembly.component(static_cast<std::size_t>(hose)).grasps.front().X_CG;

  static SimConfig gripper_config() {
    SimConfig config;
    config.initial_tool = "gripper";
    return config;
  }
  // Whether the arm got there and the fingers closed on it.
  bool grasp() {
    if (test::move_tcp(robot, X_WG * Pose(Eigen::Translation3d(0, 0, -0.05)), 3.0) >= 1e-3 ||
        test::move_tcp(robot, X_WG, 2.0) >= 1e-3 ||
        robot.command_tool(robot::tool_command(ToolAction::kCloseGripper)) !=
            robot::CommandResult::kAccepted) {
      return false;
    }
    robot.run_for(0.5);
    return robot.truth().held_component() == hose;
  }
};

// Hose retention: pulling the plug straight out, the F/T must see the pull rise past the 15 N
// retention before the plug lets go; after that it comes out.
TEST(Hose, NeedsAPullAboveItsRetention) {
  HoseInHand h;
  ASSERT_TRUE(h.grasp());
  SimulatedRobot& robot = h.robot;
  const model::Assembly& assembly = h.assembly;
  const int hose = h.hose;
  const Pose X_WG = h.X_WG;
  ASSERT_TRUE(robot.truth().retained(hose));
  const Vector3 f0 = test::force_W(robot);
  double peak_pull = 0.0;
  for (int i = 0; i < 2500; ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, 0.01, 0, 0, 0).finished());
    robot.step();
    if (robot.truth().retained(hose)) peak_pull = std::max(peak_pull, -(test::force_W(robot) - f0).z());
  }
  EXPECT_FALSE(robot.truth().retained(hose));
  // One latch, of the model's 15 N (15.3 N measured): with a weld from each side of the contact
  // the pull rose to 30.2 N, the 0.5 kg valve held to the hose by the second.
  EXPECT_GT(peak_pull, 15.0 * 0.9);
  EXPECT_LT(peak_pull, 15.0 * 1.3);
  EXPECT_GT(robot.truth().component_pose(hose).translation().z() - X_WG.translation().z(), 0.01);
  const int valve = robot.truth().component_index("valve");
  EXPECT_LT((robot.truth().component_pose(valve).translation() -
             assembly.X_WC(static_cast<std::size_t>(valve)).translation()).norm(),
            5e-4);
  RecordProperty("peak_pull_N", std::to_string(peak_pull));
}

// A plug pulled out and pushed back clicks in, and stays latched when pushed on harder than its
// retention: the push is borne by its shoulder on the port, as a push-in fitting's is. When the
// latch took any axial load, the weld's own draw into the seat let it go again 1 ms after the
// click (19.6 N), and in a trial the insertion's push did (15.4 N, 21 ms after).
TEST(Hose, ClicksBackInAndStaysLatchedWhenPushedOnHarderThanItsRetention) {
  HoseInHand h;
  ASSERT_TRUE(h.grasp());
  SimulatedRobot& robot = h.robot;
  const int hose = h.hose;
  ASSERT_TRUE(robot.truth().retained(hose));
  const Vector3 f0 = test::force_W(robot);
  const double z0 = robot.truth().component_pose(hose).translation().z();
  for (int i = 0; i < 3000 && robot.truth().component_pose(hose).translation().z() < z0 + 0.004;
       ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, 0.01, 0, 0, 0).finished());
    robot.step();
  }
  ASSERT_FALSE(robot.truth().retained(hose));
  double peak_push = 0.0;
  bool clicked = false;
  for (int i = 0; i < 6000 && peak_push < 40.0; ++i) {
    test::command_tcp_twist(robot, (Twist() << 0, 0, -0.005, 0, 0, 0).finished());
    robot.step();
    clicked = clicked || robot.truth().retained(hose);
    if (clicked) {
      peak_push = std::max(peak_push, (test::force_W(robot) - f0).z());
      ASSERT_TRUE(robot.truth().retained(hose)) << "let go at a push of " << peak_push << " N";
    }
  }
  EXPECT_TRUE(clicked);
  EXPECT_GT(peak_push, 2.0 * 15.0);
  RecordProperty("peak_push_N", std::to_string(peak_push));
}

}  // namespace
}  // namespace maintbot::sim
