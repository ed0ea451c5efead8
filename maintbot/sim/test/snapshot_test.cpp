// SimulatedRobot::snapshot()/restore(): the execution journal resumes a killed run on a new robot
// from the snapshot of the last completed skill primitive, and the resumed run must end exactly
// where the uninterrupted one does. The invariant checked is bit-identity: N steps after
// restore(snapshot()) give the same bytes as the N steps the original robot takes, with F/T and
// pixel noise on (so the random generators are part of it), the arm moving, the gripper closing
// and the camera delivering frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "maintbot/core/error.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

SimConfig noisy_config() {
  SimConfig config;
  config.seed = 7;
  config.initial_tool = "gripper";
  config.faults.force_torque.force_noise_n = 0.3;
  config.faults.force_torque.torque_noise_nm = 0.03;
  config.faults.camera.pixel_noise_px = 0.5;
  return config;
}

// A joint velocity command that varies with the step, so the cascade's ramp and integrators work.
robot::VectorX command(long k) {
  robot::VectorX qd(6);
  for (Eigen::Index i = 0; i < 6; ++i) {
    qd[i] = 0.2 * std::sin(0.004 * static_cast<double>(k) + static_cast<double>(i));
  }
  return qd;
}

// Everything observable through the robot after a step, as bytes.
std::string observe(const SimulatedRobot& robot) {
  std::string bytes;
  const auto put = [&](const void* p, std::size_t n) {
    bytes.append(static_cast<const char*>(p), n);
  };
  robot::JointState js;
  robot.read_joint_state(js);
  put(&js.time_s, sizeof js.time_s);
  put(js.q.data(), sizeof(double) * 6);
  put(js.qd.data(), sizeof(double) * 6);
  put(js.tau.data(), sizeof(double) * 6);
  const Wrench F = robot.wrist_wrench();
  put(F.data(), sizeof(double) * 6);
  robot::CameraFrame frame;
  if (robot.read_camera(frame)) {
    put(&frame.sequence, sizeof frame.sequence);
    for (const robot::ImagePoint& p : frame.points) put(p.uv.data(), sizeof(double) * 2);
  }
  const robot::ToolStatus tool = robot.tool_status();
  bytes += tool.mounted_tool;
  put(&tool.activity, sizeof tool.activity);
  put(&tool.gripper_opening_m, sizeof tool.gripper_opening_m);
  // Kinematic quantities MuJoCo derives inside a step (body poses, read between steps).
  for (int c = 0; c < static_cast<int>(robot.component_names().size()); ++c) {
    const Pose X = robot.truth().component_pose(c);
    put(X.data(), sizeof(double) * 16);
  }
  const mjData* d = MujocoAccess::data(robot);
  const mjModel* m = MujocoAccess::model(robot);
  put(d->qpos, sizeof(double) * static_cast<std::size_t>(m->nq));
  put(d->qvel, sizeof(double) * static_cast<std::size_t>(m->nv));
  put(d->qacc_warmstart, sizeof(double) * static_cast<std::size_t>(m->nv));
  return bytes;
}

// Runs steps [from, to) of the command schedule, recording the observation after each.
std::vector<std::string> run(SimulatedRobot& robot, long from, long to) {
  std::vector<std::string> trace;
  for (long k = from; k < to; ++k) {
    (void)robot.command_joint_velocity(command(k));
    if (k == 350) {
      robot::ToolCommand close;
      close.action = robot::ToolAction::kCloseGripper;
      (void)robot.command_tool(close);
    }
    robot.step();
    trace.push_back(observe(robot));
  }
  return trace;
}

void expect_same_trace(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k] == b[k]) << "the traces part at step " << k << " after the restore";
  }
}

// 300 steps in (mid-motion), the gripper closes at step 350, so the snapshot's continuation sees
// the ramp, the fingers' settle logic and 75 camera frames at 20 Hz.
constexpr long kSnapshotStep = 300;
constexpr long kStepsAfter = 1500;

TEST(SimSnapshot, RestoreOnANewRobotContinuesBitForBit) {
  const CellDescription cell = test::scenario_cell("peg_in_hole");
  SimulatedRobot original(cell, noisy_config());
  (void)run(original, 0, kSnapshotStep);
  const SimSnapshot snapshot = original.snapshot();
  const std::string at_snapshot = observe(original);
  const std::vector<std::string> expected =
      run(original, kSnapshotStep, kSnapshotStep + kStepsAfter);

  SimulatedRobot resumed(cell, noisy_config());
  resumed.restore(snapshot);
  EXPECT_TRUE(observe(resumed) == at_snapshot) << "restore alone must reproduce what was read";
  expect_same_trace(expected, run(resumed, kSnapshotStep, kSnapshotStep + kStepsAfter));
}

TEST(SimSnapshot, RestoreOnTheSameRobotRewindsIt) {
  const CellDescription cell = test::scenario_cell("peg_in_hole");
  SimulatedRobot robot(cell, noisy_config());
  (void)run(robot, 0, kSnapshotStep);
  const SimSnapshot snapshot = robot.snapshot();
  const std::vector<std::string> first = run(robot, kSnapshotStep, kSnapshotStep + kStepsAfter);
  robot.restore(snapshot);
  expect_same_trace(first, run(robot, kSnapshotStep, kSnapshotStep + kStepsAfter));
}

TEST(SimSnapshot, SnapshotOfAnotherCellOrGarbageIsRefusedAndChangesNothing) {
  SimulatedRobot valve(test::scenario_cell("valve"), noisy_config());
  SimulatedRobot peg(test::scenario_cell("peg_in_hole"), noisy_config());
  (void)run(peg, 0, 10);
  const std::string before = observe(peg);
  EXPECT_THROW(peg.restore(valve.snapshot()), ScenarioError);
  SimSnapshot truncated = peg.snapshot();
  truncated.bytes.resize(truncated.bytes.size() / 2);
  EXPECT_THROW(peg.restore(truncated), ScenarioError);
  EXPECT_THROW(peg.restore(SimSnapshot{"not a snapshot"}), ScenarioError);
  EXPECT_TRUE(observe(peg) == before);
}

}  // namespace
}  // namespace maintbot::sim
