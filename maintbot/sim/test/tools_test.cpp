#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

using robot::ToolAction;
using robot::ToolCommand;

constexpr double kG = 9.81;

// Mean world-frame sensor force over `seconds` of holding still.
Vector3 mean_force_W(SimulatedRobot& robot, double seconds) {
  Vector3 sum = Vector3::Zero();
  const auto n = static_cast<int>(seconds / robot.control_period_s());
  for (int i = 0; i < n; ++i) {
    robot.step();
    sum += test::force_W(robot);
  }
  return sum / n;
}

// The F/T sensor carries the flange side: mounting the 0.80 kg gripper (assembly.yaml) must add
// exactly its weight, m g = 7.848 N downwards, within 2 % (issue 6); the bare reading is the
// flange's own 0.15 kg.
TEST(ForceTorque, ReadsTheMountedToolWeightWithinTwoPercent) {
  const CellDescription cell = test::scenario_cell("valve");
  SimulatedRobot bare(cell);
  SimConfig with_tool;
  with_tool.initial_tool = "gripper";
  SimulatedRobot loaded(cell, with_tool);
  bare.run_for(0.5);
  loaded.run_for(0.5);
  const Vector3 f_bare = mean_force_W(bare, 0.5);
  const Vector3 f_loaded = mean_force_W(loaded, 0.5);
  const double weight = 0.80 * kG;
  EXPECT_NEAR(-(f_loaded - f_bare).z(), weight, 0.02 * weight);
  EXPECT_NEAR(-f_bare.z(), 0.15 * kG, 0.02 * 0.15 * kG);
  EXPECT_LT((f_loaded - f_bare).head<2>().norm(), 0.02 * weight);
  RecordProperty("tool_weight_N", std::to_string(-(f_loaded - f_bare).z()));
}

// The torque is about the sensor's own point: a known push on the mounted tool, applied at the
// tool body's centre of mass, must read as f and r × f with r from the sensor site to that point,
// in the sensor frame, within 3 % (MuJoCo's own torque sensor read 1.6 N·m for this 1.0 N·m;
// the simulated sensor now derives the load from the mount weld, see mechanical_load()).
// A push of 20 N sideways on a body of the mounted tool reads as that force and its moment
// about the sensor point, within 3 %: on the tool's housing, and on a finger, 0.1 m below the
// sensor and carried by the finger's slide joint (the load a part pulled sideways off a shaft
// puts on the fingers that hold it).
void expect_push_reads_about_the_sensor_point(const char* body_name) {
  SimConfig config;
  config.initial_tool = "gripper";
  SimulatedRobot robot(test::scenario_cell("valve"), config);
  robot.run_for(0.5);
  const auto mean_wrench = [&](double seconds) {
    Wrench sum = Wrench::Zero();
    const auto n = static_cast<int>(seconds / robot.control_period_s());
    for (int i = 0; i < n; ++i) {
      robot.step();
      sum += robot.wrist_wrench();
    }
    return Wrench(sum / n);
  };
  const Wrench before = mean_wrench(0.3);
  const mjModel* m = MujocoAccess::model(robot);
  // The test pushes on the tool the way a contact would; the robot offers no such input.
  auto* d = const_cast<mjData*>(MujocoAccess::data(robot));
  const int body = mj_name2id(m, mjOBJ_BODY, body_name);
  const int site = mj_name2id(m, mjOBJ_SITE, "ft");
  ASSERT_GE(body, 0);
  ASSERT_GE(site, 0);
  const Vector3 f_W(20.0, 0.0, 0.0);
  for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * body + k] = f_W[k];
  robot.run_for(0.3);
  const Wrench after = mean_wrench(0.3);
  const Vector3 r_W =
      Vector3(d->xipos[3 * body], d->xipos[3 * body + 1], d->xipos[3 * body + 2]) -
      Vector3(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
  Eigen::Matrix3d R_WS;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R_WS(i, j) = d->site_xmat[9 * site + 3 * i + j];
  }
  const Vector3 f_S = R_WS.transpose() * f_W;
  const Vector3 tau_S = R_WS.transpose() * r_W.cross(f_W);
  const Wrench delta = after - before;
  EXPECT_LT((delta.head<3>() - f_S).norm(), 0.03 * f_W.norm()) << body_name;
  EXPECT_LT((delta.tail<3>() - tau_S).norm(), 0.03 * tau_S.norm())
      << body_name << ": read " << delta.tail<3>().transpose() << " N m for " << tau_S.transpose();
}

TEST(ForceTorque, TorqueIsAboutTheSensorPoint) {
  expect_push_reads_about_the_sensor_point("tool_gripper");
}

TEST(ForceTorque, APushOnAFingerReadsItsMomentAboutTheSensorPoint) {
  expect_push_reads_about_the_sensor_point("tool_gripper_finger_l_body");
}

// Configured noise and bias show up with their statistics: bias as the mean offset, noise as the
// sample standard deviation (5000 seeded samples: the estimate is within 5 % of sigma).
TEST(ForceTorque, NoiseAndBiasHaveTheConfiguredStatistics) {
  SimConfig config;
  config.seed = 42;
  config.faults.force_torque.force_noise_n = 0.5;
  config.faults.force_torque.bias = (Wrench() << 1.0, -2.0, 3.0, 0, 0, 0).finished();
  const CellDescription cell = test::scenario_cell("valve");
  SimulatedRobot clean(cell);
  SimulatedRobot noisy(cell, config);
  double sum = 0.0;
  double sum2 = 0.0;
  Wrench mean = Wrench::Zero();
  constexpr int kSamples = 5000;
  for (int i = 0; i < kSamples; ++i) {
    clean.step();
    noisy.step();
    const Wrench d = noisy.wrist_wrench() - clean.wrist_wrench();
    mean += d / kSamples;
    sum += d.x();
    sum2 += d.x() * d.x();
  }
  const double sd = std::sqrt(sum2 / kSamples - (sum / kSamples) * (sum / kSamples));
  EXPECT_NEAR(sd, 0.5, 0.025);
  EXPECT_NEAR(mean.y(), -2.0, 0.05);
  EXPECT_NEAR(mean.z(), 3.0, 0.05);
}

// Tool change by direct commands: approach the parked gripper from above, couple, lift it out of
// the rack (it follows the flange to within 1 mm), put it back, release, move away (it stays in its
// slot within 1 mm), then couple again. Coupling away from the tool is refused.
TEST(ToolChanger, AttachesReleasesAndReattaches) {
  const model::Assembly assembly = test::scenario("valve");
  SimulatedRobot robot(build_cell(assembly, default_arm_mjcf_path()));
  const Pose X_WR = assembly.tools()[0].X_WR;  // gripper TCP in its slot
  const Pose X_KT = robot.layout().tools[0].X_KT;
  const Pose X_WK = X_WR * X_KT.inverse();  // where the flange face must go
  Pose above = X_WK;
  above.translation().z() += 0.05;

  const ToolCommand attach = robot::tool_command(ToolAction::kAttach, "gripper");
  EXPECT_EQ(robot.command_tool(attach), robot::CommandResult::kRejected);  // far away

  ASSERT_LT(test::move_tcp(robot, above, 4.0), 1e-3);
  ASSERT_LT(test::move_tcp(robot, X_WK, 2.0), 1e-3);
  ASSERT_EQ(robot.command_tool(attach), robot::CommandResult::kAccepted);
  EXPECT_EQ(robot.tool_status().mounted_tool, "gripper");
  robot.run_for(0.2);
  ASSERT_LT(test::move_tcp(robot, X_WR * Pose(Eigen::Translation3d(0, 0, -0.08)), 2.0), 1e-3);
  const int tcp = mj_name2id(MujocoAccess::model(robot), mjOBJ_SITE, "tool_gripper_tcp");
  const double* p = MujocoAccess::data(robot)->site_xpos + 3 * tcp;
  EXPECT_LT((Vector3(p[0], p[1], p[2]) - robot.tcp_pose().translation()).norm(), 1e-3);

  ASSERT_LT(test::move_tcp(robot, X_WR, 2.0), 1e-3);
  ASSERT_EQ(robot.command_tool(robot::tool_command(ToolAction::kRelease)),
            robot::CommandResult::kAccepted);
  EXPECT_TRUE(robot.tool_status().mounted_tool.empty());
  ASSERT_LT(test::move_tcp(robot, above, 2.0), 1e-3);
  robot.run_for(0.3);
  EXPECT_LT((Vector3(p[0], p[1], p[2]) - X_WR.translation()).norm(), 1e-3);

  ASSERT_LT(test::move_tcp(robot, X_WK, 2.0), 1e-3);
  EXPECT_EQ(robot.command_tool(attach), robot::CommandResult::kAccepted);
  EXPECT_EQ(robot.tool_status().mounted_tool, "gripper");
}

}  // namespace
}  // namespace maintbot::sim
