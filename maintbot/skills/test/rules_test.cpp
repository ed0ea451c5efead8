// Each decision rule (9)–(14) of the paper, true and false.
#include "maintbot/skills/rules.hpp"

#include <gtest/gtest.h>

namespace maintbot::skills {
namespace {

TEST(Rule9GetTool, TrueWhenFlangeEmptyOrCarriesAnotherTool) {
  EXPECT_TRUE(rule_get_tool(1u, std::nullopt));  // tool_{i-1} = ∅
  EXPECT_TRUE(rule_get_tool(1u, 0u));            // tool_i ≠ tool_{i-1}
  EXPECT_FALSE(rule_get_tool(1u, 1u));           // already mounted
  EXPECT_FALSE(rule_get_tool(std::nullopt, 0u));  // the step needs no tool
}

TEST(Rule10PutTool, TrueWhenNextToolDiffersOrPlanEnds) {
  EXPECT_TRUE(rule_put_tool(0u, 1u, false));
  EXPECT_TRUE(rule_put_tool(0u, std::nullopt, true));  // MP_{i+1} = ∅
  EXPECT_FALSE(rule_put_tool(0u, 0u, false));
  EXPECT_FALSE(rule_put_tool(std::nullopt, 0u, false));  // nothing mounted
}

TEST(Rule11RoughPos, TrueUnlessTheRobotIsAtTheGoal) {
  const Pose X_WG = pose_from_xyz_rpy(Vector3(0.4, 0.1, 0.2), Vector3(3.14159, 0, 0));
  EXPECT_FALSE(rule_rough_pos(X_WG, X_WG, 5e-4, 0.01));
  Pose near = X_WG;
  near.translation().x() += 4e-4;  // inside 0.5 mm
  EXPECT_FALSE(rule_rough_pos(X_WG, near, 5e-4, 0.01));
  Pose off = X_WG;
  off.translation().x() += 6e-4;
  EXPECT_TRUE(rule_rough_pos(X_WG, off, 5e-4, 0.01));
  Pose turned = X_WG;
  turned.linear() = turned.linear() * Eigen::AngleAxisd(0.02, Vector3::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(rule_rough_pos(X_WG, turned, 5e-4, 0.01));
}

TEST(Rule12FinePos, TrueForUncertainGoalsWithFeatures) {
  EXPECT_TRUE(rule_fine_pos(PoseSource::kPrior, true));
  EXPECT_TRUE(rule_fine_pos(PoseSource::kPerceived, true));
  EXPECT_FALSE(rule_fine_pos(PoseSource::kVerified, true));    // p_g = p_vp already
  EXPECT_FALSE(rule_fine_pos(PoseSource::kPredefined, true));  // storage, rack
  EXPECT_FALSE(rule_fine_pos(PoseSource::kPerceived, false));  // nothing to servo on
}

TEST(Rule13PutObj, TrueWhenNextStepIsOnAnotherComponent) {
  EXPECT_TRUE(rule_put_obj(2u, 1u, true));
  EXPECT_TRUE(rule_put_obj(std::nullopt, 1u, true));  // last step
  EXPECT_FALSE(rule_put_obj(1u, 1u, true));           // the next MP continues with it
  EXPECT_FALSE(rule_put_obj(2u, 1u, false));          // not holding it (assembled in place)
}

TEST(Rule14GetObj, TrueInAssemblyWhenNotHeld) {
  EXPECT_TRUE(rule_get_obj(planning::PlanSense::kAssembly, false));
  EXPECT_FALSE(rule_get_obj(planning::PlanSense::kAssembly, true));
  EXPECT_FALSE(rule_get_obj(planning::PlanSense::kDisassembly, false));
}

}  // namespace
}  // namespace maintbot::skills
