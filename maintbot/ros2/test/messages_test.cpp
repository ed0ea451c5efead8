// The JSON halves of the wire: the cell's info and the tool's messages cross it exactly (poses as
// the 12 numbers of [R | p], doubles at full precision), and what is not such a message is a
// typed InputError naming the field.
#include <gtest/gtest.h>

#include <numbers>

#include "maintbot/core/error.hpp"
#include "maintbot/ros2/cell_info.hpp"
#include "maintbot/ros2/test/fake_cell.hpp"
#include "maintbot/ros2/tool_messages.hpp"

namespace maintbot::ros2 {
namespace {

TEST(CellInfo, RoundTripsTheChainSoItsKinematicsAgreeToTheBit) {
  testing::FakeArm arm;
  CellInfo info = describe_cell(arm);
  info.scenario = "peg_in_hole";
  info.seed = 7;
  const Pose X_KT =
      pose_from_xyz_rpy(Vector3(0.1, -0.2, 0.05), Vector3(0.3, -1.1, std::numbers::pi / 7));
  info.tool_offsets_X_KT = {X_KT};
  const CellInfo back = cell_info_from_json(nlohmann::json::parse(cell_info_to_json(info).dump()));
  EXPECT_EQ(back.scenario, "peg_in_hole");
  EXPECT_EQ(back.seed, 7U);
  EXPECT_EQ(back.joint_names, (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(back.tool_offsets_X_KT[0].matrix(), X_KT.matrix());
  const robot::VectorX q = (robot::VectorX(2) << 0.7, -1.3).finished();
  EXPECT_EQ(back.chain->forward(q, robot::ArmFrame::kFlange).matrix(),
            arm.kinematics().forward(q, robot::ArmFrame::kFlange).matrix());
  EXPECT_EQ(back.chain->limits().velocity, arm.kinematics().limits().velocity);
}

TEST(CellInfo, AMissingOrMistypedFieldIsAnInputErrorNamingIt) {
  testing::FakeArm arm;
  nlohmann::json j = cell_info_to_json(describe_cell(arm));
  j.erase("control_period_s");
  try {
    (void)cell_info_from_json(j);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "control_period_s");
  }
  j = cell_info_to_json(describe_cell(arm));
  j["joint_names"] = 3;
  EXPECT_THROW((void)cell_info_from_json(j), InputError);
  EXPECT_THROW((void)pose_from_json(nlohmann::json::array({1, 2, 3})), InputError);
}

TEST(ToolMessages, CommandAndStatusRoundTripAndUnknownActionsAreRefused) {
  robot::ToolCommand c = robot::tool_command(robot::ToolAction::kTurn, "screwdriver");
  c.direction = robot::TurnDirection::kTighten;
  c.angle_rad = 2.0 * std::numbers::pi / 3.0;
  const robot::ToolCommand back = tool_command_from_json(tool_command_to_json(c));
  EXPECT_EQ(back.action, robot::ToolAction::kTurn);
  EXPECT_EQ(back.direction, robot::TurnDirection::kTighten);
  EXPECT_EQ(back.angle_rad, c.angle_rad);  // exact: JSON keeps 17 significant digits

  robot::ToolStatus s;
  s.mounted_tool = "gripper";
  s.activity = robot::ToolActivity::kFailed;
  s.message = "no part between the fingers";
  s.gripper_opening_m = 0.0123456789012345;
  s.gripper_force_n = 18.75;
  s.X_FT = pose_from_xyz_rpy(Vector3(0, 0, 0.12), Vector3(0, 0, 0.4));
  const robot::ToolStatus t = tool_status_from_json(tool_status_to_json(s));
  EXPECT_EQ(t.activity, robot::ToolActivity::kFailed);
  EXPECT_EQ(t.message, s.message);
  EXPECT_EQ(t.gripper_opening_m, s.gripper_opening_m);
  EXPECT_EQ(t.gripper_force_n, 18.75);  // the executor's grasp decisions read it
  EXPECT_EQ(t.X_FT.matrix(), s.X_FT.matrix());

  nlohmann::json j = tool_command_to_json(c);
  j["action"] = "explode";
  try {
    (void)tool_command_from_json(j);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "action");
  }
}

}  // namespace
}  // namespace maintbot::ros2
