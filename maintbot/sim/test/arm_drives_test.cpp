// An arm's joint drives from the side file beside its arm file (issue 20): read with located
// errors, and the cell's cascade runs with them (a slower velocity loop lags a velocity step).
#include "maintbot/sim/arm_drives.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/cell.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

namespace fs = std::filesystem;

// A folder with the LWA4p's arm file as arm.xml and `drives` as its arm.drives.yaml.
std::string arm_with_drives(const std::string& tag, const std::string& drives) {
  const fs::path dir = fs::temp_directory_path() / ("maintbot_arm_drives_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(default_arm_mjcf_path(), dir / "arm.xml");
  if (!drives.empty()) std::ofstream(dir / "arm.drives.yaml") << drives;
  return (dir / "arm.xml").string();
}

TEST(ArmDrives, WithoutASideFileTheCellsDefaultsStand) {
  const ArmDrives d = read_arm_drives(arm_with_drives("none", ""), 6);
  EXPECT_TRUE(d.file.empty());
  SimConfig config;
  apply_arm_drives(d, config);
  EXPECT_EQ(config.velocity_bandwidth, SimConfig{}.velocity_bandwidth);
  EXPECT_FALSE(config.cascade_gains);
}

TEST(ArmDrives, TheSideFilesValuesReachTheConfiguration) {
  const ArmDrives d =
      read_arm_drives(arm_with_drives("values",
                                      "velocity_bandwidth: 40\nmax_acceleration: 6.5\n"
                                      "gains:\n  kp_position: [1, 2, 3, 4, 5, 6]\n"
                                      "  ki_position: [1, 1, 1, 1, 1, 1]\n"
                                      "  kp_velocity: [9, 9, 9, 9, 9, 9]\n"
                                      "  ki_velocity: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]\n"),
                      6);
  SimConfig config;
  apply_arm_drives(d, config);
  EXPECT_DOUBLE_EQ(config.velocity_bandwidth, 40.0);
  EXPECT_DOUBLE_EQ(config.max_acceleration, 6.5);
  ASSERT_TRUE(config.cascade_gains);
  EXPECT_DOUBLE_EQ(config.cascade_gains->kp_position[5], 6.0);
  EXPECT_DOUBLE_EQ(config.cascade_gains->ki_velocity[0], 0.5);
}

// A stated ramp is the arm's acceleration limit in its kinematics (the controller obeys it); an
// arm whose drives state none reports none.
TEST(ArmDrives, AStatedAccelerationIsEveryJointsLimitInTheKinematics) {
  for (const auto& [tag, drives, expected] :
       {std::tuple<std::string, std::string, double>{"accel", "max_acceleration: 6.5\n", 6.5},
        {"no_accel", "velocity_bandwidth: 40\n", 0.0}}) {
    const std::string arm = arm_with_drives(tag, drives);
    SimConfig config;
    apply_arm_drives(read_arm_drives(arm, 6), config);
    config.initial_tool = "gripper";
    const SimulatedRobot robot(build_cell(test::scenario("peg_in_hole"), arm), config);
    const robot::VectorX& a = robot.kinematics().limits().acceleration;
    if (expected > 0.0) {
      ASSERT_EQ(a.size(), 6) << tag;
      EXPECT_TRUE((a.array() == expected).all()) << tag;
    } else {
      EXPECT_EQ(a.size(), 0) << tag;
    }
  }
}

// Each bad file is refused at the line and column of what is wrong.
TEST(ArmDrives, ABadSideFileIsRefusedWhereItIsWrong) {
  struct Case {
    const char* tag;
    const char* text;
    std::size_t line, column;
    const char* says;
  };
  const Case cases[] = {
      {"unknown", "velocity_bandwidth: 40\nbandwith: 3\n", 2, 1, "unknown key 'bandwith'"},
      {"negative", "max_acceleration: -1\n", 1, 19, "max_acceleration"},
      {"short",
       "gains:\n  kp_position: [1, 2]\n  ki_position: [1, 1, 1, 1, 1, 1]\n"
       "  kp_velocity: [1, 1, 1, 1, 1, 1]\n  ki_velocity: [1, 1, 1, 1, 1, 1]\n",
       2, 16, "2 values for an arm of 6 joints"},
      {"missing", "gains:\n  kp_position: [1, 1, 1, 1, 1, 1]\n", 2, 3,
       "missing field 'ki_position'"},
      {"syntax", "velocity_bandwidth: [40\n", 2, 1, "YAML syntax error"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.tag);
    const std::string arm = arm_with_drives(c.tag, c.text);
    try {
      (void)read_arm_drives(arm, 6);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_EQ(e.where().line, c.line) << e.what();
      EXPECT_EQ(e.where().column, c.column) << e.what();
      EXPECT_NE(e.where().file.find("arm.drives.yaml"), std::string::npos);
    }
  }
}

// A velocity step on one joint: with the file's 10 rad/s loop the joint has reached much less of
// it after 30 ms than with the LWA4p's 80 rad/s: 0.27 against 1.11 (its PI overshoot) measured;
// a first-order loop would give 1 - e^(-w t) = 26 % and 91 %.
TEST(ArmDrives, ASlowerVelocityLoopFromTheFileLagsAVelocityStep) {
  const auto speed_after = [](const std::string& drives, const std::string& tag) {
    const std::string arm = arm_with_drives(tag, drives);
    SimConfig config;
    apply_arm_drives(read_arm_drives(arm, 6), config);
    SimulatedRobot robot(build_arm_cell(arm), config);
    robot::VectorX qd = robot::VectorX::Zero(6);
    qd[0] = 0.5;
    (void)robot.command_joint_velocity(qd);
    for (int i = 0; i < 30; ++i) robot.step();
    robot::JointState js;
    robot.read_joint_state(js);
    return js.qd[0] / 0.5;
  };
  const double fast = speed_after("velocity_bandwidth: 80\nmax_acceleration: 1000\n", "fast");
  const double slow = speed_after("velocity_bandwidth: 10\nmax_acceleration: 1000\n", "slow");
  EXPECT_GT(fast, 0.75) << fast;
  EXPECT_LT(slow, 0.45) << slow;
  EXPECT_GT(slow, 0.05);
}

}  // namespace
}  // namespace maintbot::sim
