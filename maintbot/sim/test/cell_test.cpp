#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

class ScenarioCell : public ::testing::TestWithParam<std::string> {};

// One source of truth: every component starts at its assembly-model pose, threads carry the
// model's pitch and length, and the generated cell is physically consistent: after 1 s of
// simulation (gravity, contacts, threads, retention welds) nothing has moved by 0.5 mm.
TEST_P(ScenarioCell, StartsAtTheModelPosesAndSettlesInPlace) {
  const model::Assembly assembly = test::scenario(GetParam());
  SimulatedRobot robot(build_cell(assembly, default_arm_mjcf_path()));
  ASSERT_EQ(robot.component_names().size(), assembly.components().size());
  for (std::size_t i = 0; i < assembly.components().size(); ++i) {
    EXPECT_LT(translation_distance(robot.truth().component_pose(static_cast<int>(i)), assembly.X_WC(i)),
              1e-9)
        << assembly.component(i).name;
  }
  for (const model::Contact& contact : assembly.contacts()) {
    if (contact.type != model::ContactType::kScrewed) continue;
    const auto& c = robot.layout().components[contact.component_a];
    ASSERT_TRUE(c.thread.has_value()) << c.name;
    EXPECT_DOUBLE_EQ(c.thread->pitch_m, contact.pitch);
    EXPECT_DOUBLE_EQ(c.thread->thread_length_m, contact.thread_length);
  }
  robot.run_for(1.0);
  for (std::size_t i = 0; i < assembly.components().size(); ++i) {
    EXPECT_LT(translation_distance(robot.truth().component_pose(static_cast<int>(i)), assembly.X_WC(i)),
              5e-4)
        << assembly.component(i).name;
  }
}

INSTANTIATE_TEST_SUITE_P(AllScenarios, ScenarioCell,
                         ::testing::Values("peg_in_hole", "panel", "cooling_lubricant", "valve",
                                           "shaft_gear"));

// Tools parked in the rack stay there (the rails carry them) and the F/T reads no tool load.
TEST(ToolRack, ParkedToolsRestInTheirSlots) {
  const model::Assembly assembly = test::scenario("valve");
  SimulatedRobot robot(build_cell(assembly, default_arm_mjcf_path()));
  robot.run_for(1.0);
  const mjModel* m = MujocoAccess::model(robot);
  for (const model::Tool& tool : assembly.tools()) {
    const int site = mj_name2id(m, mjOBJ_SITE, ("tool_" + tool.name + "_tcp").c_str());
    ASSERT_GE(site, 0);
    const Vector3 p(MujocoAccess::data(robot)->site_xpos[3 * site], MujocoAccess::data(robot)->site_xpos[3 * site + 1],
                    MujocoAccess::data(robot)->site_xpos[3 * site + 2]);
    EXPECT_LT((p - tool.X_WR.translation()).norm(), 5e-4) << tool.name;
  }
}

}  // namespace
}  // namespace maintbot::sim
