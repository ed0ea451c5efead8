// The four scenarios: sdof of every component at the start (from the geometry in
// scenarios/*/assembly.yaml), the plans step by step, observations and replanning.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "maintbot/core/error.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/planning/task_planner.hpp"

namespace maintbot::planning {
namespace {

using model::ToolKind;

model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::filesystem::path(MAINTBOT_SOURCE_DIR) / "scenarios" / name /
                              "assembly.yaml");
}

std::size_t index(const model::Assembly& a, const std::string& name) {
  const auto i = a.find_component(name);
  if (!i) throw std::runtime_error("no component " + name);
  return *i;
}

Sdof initial_sdof(const TaskPlan& p, const model::Assembly& a, const std::string& name) {
  return p.initial.at(index(a, name)).space.sdof;
}

std::string describe(const model::Assembly& a, const Plan& plan) {
  std::string s;
  for (const PlanStep& step : plan.steps) {
    s += std::string(to_string(step.mp)) + " " + a.component(step.component).name + " " +
         std::string(model::to_string(step.tool)) + "; ";
  }
  return s;
}

void expect_direction(const PlanStep& s, const Vector3& d) {
  EXPECT_LT((s.direction_W - d).norm(), 1e-12) << s.direction_W.transpose();
}

// Screws: thread ±z ∩ head plane (+z side) ∩ bore ±z = {+z}, turn about one line: rot. The block
// under them: manifold (up) ∩ screw heads (down) = nothing: fix. The hose: port ±z ∩ shoulder
// (up) = {+z}, no thread: lin. A base is fix by definition.
TEST(ScenarioSdof, Valve) {
  const model::Assembly a = scenario("valve");
  const TaskPlan p = TaskPlanner().plan(a);
  EXPECT_EQ(initial_sdof(p, a, "manifold"), Sdof::kFix);
  EXPECT_EQ(initial_sdof(p, a, "valve"), Sdof::kFix);
  EXPECT_TRUE(p.initial[index(a, "valve")].space.directions.empty());
  EXPECT_EQ(initial_sdof(p, a, "screw_1"), Sdof::kRot);
  EXPECT_EQ(initial_sdof(p, a, "screw_2"), Sdof::kRot);
  EXPECT_EQ(initial_sdof(p, a, "hose"), Sdof::kLin);
  const DisassemblySpace& screw = p.initial[index(a, "screw_1")].space;
  ASSERT_EQ(screw.directions.size(), 1u);
  EXPECT_EQ(p.samples.direction(screw.directions[0]), Vector3::UnitZ());
  ASSERT_TRUE(screw.rotation);
  EXPECT_TRUE(screw.rotation->helical);
  EXPECT_NEAR(screw.rotation->point_W.x(), 0.48, 1e-12);  // its own axis, x = 0.45 + 0.03
}

TEST(ScenarioSdof, Panel) {
  const model::Assembly a = scenario("panel");
  const TaskPlan p = TaskPlanner().plan(a);
  EXPECT_EQ(initial_sdof(p, a, "housing"), Sdof::kFix);
  EXPECT_EQ(initial_sdof(p, a, "plate"), Sdof::kFix);
  EXPECT_EQ(initial_sdof(p, a, "screw_1"), Sdof::kRot);
  EXPECT_EQ(initial_sdof(p, a, "screw_2"), Sdof::kRot);
}

TEST(ScenarioSdof, CoolingLubricantCapTurnsOnItsThread) {
  const model::Assembly a = scenario("cooling_lubricant");
  const TaskPlan p = TaskPlanner().plan(a);
  EXPECT_EQ(initial_sdof(p, a, "tank"), Sdof::kFix);
  EXPECT_EQ(initial_sdof(p, a, "cap"), Sdof::kRot);
}

// Peg: bore ±z ∩ hole bottom (up) = {+z}.
TEST(ScenarioSdof, PegInHole) {
  const model::Assembly a = scenario("peg_in_hole");
  const TaskPlan p = TaskPlanner().plan(a);
  EXPECT_EQ(initial_sdof(p, a, "block"), Sdof::kFix);
  EXPECT_EQ(initial_sdof(p, a, "peg"), Sdof::kLin);
  EXPECT_EQ(p.initial[index(a, "peg")].space.directions.size(), 1u);
}

// With the screws (and the hose) gone, the block and the plate only lie on their support: a whole
// hemisphere is open, agpp.
TEST(ScenarioSdof, SupportsLeftAloneLieOnAPlane) {
  const model::Assembly valve = scenario("valve");
  PlanRequest r;
  r.already_removed = {index(valve, "screw_1"), index(valve, "screw_2"), index(valve, "hose")};
  EXPECT_EQ(initial_sdof(TaskPlanner().plan(valve, {}, r), valve, "valve"), Sdof::kAgpp);
  const model::Assembly panel = scenario("panel");
  r.already_removed = {index(panel, "screw_1"), index(panel, "screw_2")};
  EXPECT_EQ(initial_sdof(TaskPlanner().plan(panel, {}, r), panel, "plate"), Sdof::kAgpp);
}

// Section VII / Fig. 11: both screws with the screwdriver, one tool change, the hose, the valve.
// The hose (15 N retention) leaves first, while the screws still hold the 0.5 kg valve down
// (the paper's Fig. 11 takes the screws first; in our model the pull would lift the loose valve),
// then both screws, then the valve: two tool changes.
TEST(ScenarioPlan, ValveStepByStep) {
  const model::Assembly a = scenario("valve");
  const TaskPlan p = TaskPlanner().plan(a);
  ASSERT_TRUE(p.complete());
  const auto& s = p.disassembly.steps;
  ASSERT_EQ(s.size(), 8u) << describe(a, p.disassembly);
  EXPECT_EQ(s[0].mp, Mp::kPull);
  EXPECT_EQ(s[0].component, index(a, "hose"));
  EXPECT_EQ(s[0].tool, ToolKind::kGripper);
  EXPECT_NEAR(s[0].travel, 0.012, 1e-12);  // plug 12 mm deep in the port
  EXPECT_EQ(s[1].mp, Mp::kPut);
  for (std::size_t k : {2u, 4u}) {
    EXPECT_EQ(s[k].mp, Mp::kTwist);
    EXPECT_EQ(a.component(s[k].component).kind, model::ComponentKind::kScrew);
    EXPECT_EQ(s[k].tool, ToolKind::kScrewdriver);
    expect_direction(s[k], Vector3::UnitZ());
    EXPECT_DOUBLE_EQ(s[k].travel, 0.008);  // thread_length
    EXPECT_DOUBLE_EQ(s[k].pitch, 0.0007);
    EXPECT_NEAR(s[k].clear_travel, 0.058, 1e-12);  // 50 mm block + 8 mm thread
    EXPECT_EQ(s[k + 1].mp, Mp::kPut);
    EXPECT_EQ(s[k + 1].component, s[k].component);
    EXPECT_EQ(s[k + 1].tool, ToolKind::kScrewdriver);
  }
  EXPECT_NE(s[2].component, s[4].component);
  EXPECT_EQ(s[6].mp, Mp::kMove);
  EXPECT_EQ(s[6].component, index(a, "valve"));
  EXPECT_EQ(s[6].sdof, Sdof::kAgpp);
  expect_direction(s[6], Vector3::UnitZ());
  EXPECT_EQ(s[7].mp, Mp::kPut);
  expect_direction(s[7], -Vector3::UnitZ());
  std::size_t changes = 0;
  for (std::size_t k = 1; k < s.size(); ++k) changes += s[k].tool != s[k - 1].tool;
  EXPECT_EQ(changes, 2u);
  // The assembly keeps the gripper from the valve for the hose (pushed in, the plug presses the
  // valve onto the manifold: nothing lifts it), then screws: valve, hose, screws.
  const auto& as = p.assembly.steps;
  ASSERT_EQ(as.size(), 8u) << describe(a, p.assembly);
  EXPECT_EQ(as[1].component, index(a, "valve"));
  EXPECT_EQ(as[3].component, index(a, "hose"));
  EXPECT_EQ(as[3].mp, Mp::kPull);
  expect_direction(as[3], -Vector3::UnitZ());
  for (std::size_t k : {5u, 7u}) {
    EXPECT_EQ(as[k].mp, Mp::kTwist);
    EXPECT_EQ(as[k].tool, ToolKind::kScrewdriver);
    expect_direction(as[k], -Vector3::UnitZ());
  }
  // Gripper (hose), screwdriver, gripper (valve); gripper held for valve and hose, screwdriver:
  // 4. Three would need the screws out before the hose, which lifts the loose valve.
  EXPECT_EQ(p.tool_fetches, 4u);
  EXPECT_EQ(p.disassembly_blocks.size(), 3u);  // {hose}, {screws}, {valve}
  EXPECT_EQ(p.assembly_blocks.size(), 2u);     // {valve}, {hose, screws}
}

// Whole-program tool fetches of the other scenarios: panel screwdriver, gripper (plate; held
// for it again), screwdriver = 3; peg and cooling lubricant one gripper throughout = 1.
TEST(ScenarioPlan, ToolFetchesOverTheWholeProgram) {
  const std::vector<std::pair<std::string, std::size_t>> fetches{
      {"peg_in_hole", 1}, {"panel", 3}, {"cooling_lubricant", 1}, {"valve", 4}};
  for (const auto& [name, n] : fetches) {
    const TaskPlan p = TaskPlanner().plan(scenario(name));
    EXPECT_EQ(p.tool_fetches, n) << name;
    EXPECT_EQ(p.tool_fetches, tool_fetches({&p.disassembly, &p.assembly})) << name;
  }
  // Per wave, with the assembly the exact inverse, the valve's hose goes back last, after the
  // screws: gripper, screwdriver, gripper | screwdriver, gripper = 5.
  PlannerOptions per_wave;
  per_wave.joint_sequencing = false;
  EXPECT_EQ(TaskPlanner(per_wave).plan(scenario("valve")).tool_fetches, 5u);
}

TEST(ScenarioPlan, PanelStepByStep) {
  const model::Assembly a = scenario("panel");
  const TaskPlan p = TaskPlanner().plan(a);
  const auto& s = p.disassembly.steps;
  ASSERT_EQ(s.size(), 6u) << describe(a, p.disassembly);
  for (std::size_t k : {0u, 2u}) {
    EXPECT_EQ(s[k].mp, Mp::kTwist);
    EXPECT_EQ(s[k].tool, ToolKind::kScrewdriver);
    EXPECT_DOUBLE_EQ(s[k].travel, 0.008);
    EXPECT_DOUBLE_EQ(s[k].pitch, 0.0008);
    EXPECT_NEAR(s[k].clear_travel, 0.014, 1e-12);  // 6 mm plate + 8 mm thread
    EXPECT_EQ(s[k + 1].mp, Mp::kPut);
  }
  EXPECT_EQ(s[4].mp, Mp::kMove);
  EXPECT_EQ(s[4].component, index(a, "plate"));
  EXPECT_EQ(s[4].tool, ToolKind::kGripper);
  EXPECT_EQ(s[5].mp, Mp::kPut);
}

// The cap is a cover: the gripper turns it (2 turns of 3 mm pitch = 6 mm of thread).
TEST(ScenarioPlan, CoolingLubricantCapIsTwistedByTheGripper) {
  const model::Assembly a = scenario("cooling_lubricant");
  const TaskPlan p = TaskPlanner().plan(a);
  const auto& s = p.disassembly.steps;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].mp, Mp::kTwist);
  EXPECT_EQ(s[0].tool, ToolKind::kGripper);
  EXPECT_DOUBLE_EQ(s[0].travel, 0.006);
  EXPECT_DOUBLE_EQ(s[0].pitch, 0.003);
  expect_direction(s[0], Vector3::UnitZ());
  EXPECT_EQ(s[1].mp, Mp::kPut);
}

TEST(ScenarioPlan, PegIsPulledOutOfItsBore) {
  const model::Assembly a = scenario("peg_in_hole");
  const TaskPlan p = TaskPlanner().plan(a);
  const auto& s = p.disassembly.steps;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].mp, Mp::kPull);
  EXPECT_EQ(s[0].tool, ToolKind::kGripper);
  EXPECT_NEAR(s[0].travel, 0.04, 1e-12);  // 40 mm in the hole
  expect_direction(s[0], Vector3::UnitZ());
  const auto& as = p.assembly.steps;
  ASSERT_EQ(as.size(), 2u);
  EXPECT_EQ(as[0].mp, Mp::kPut);   // taken from storage
  EXPECT_EQ(as[1].mp, Mp::kPull);  // inserted
  expect_direction(as[1], -Vector3::UnitZ());
}

// |MP| over disassembly and assembly: two per component each way (process MP + put), and one
// without explicit puts. docs/planning.md compares these with the paper's 4, 10, 2, 12.
TEST(ScenarioPlan, ManipulationPrimitiveCounts) {
  const std::vector<std::pair<std::string, std::size_t>> removable{
      {"peg_in_hole", 1}, {"panel", 3}, {"cooling_lubricant", 1}, {"valve", 4}};
  PlannerOptions no_put;
  no_put.explicit_put = false;
  for (const auto& [name, n] : removable) {
    const model::Assembly a = scenario(name);
    const TaskPlan p = TaskPlanner().plan(a);
    EXPECT_EQ(p.disassembly.steps.size() + p.assembly.steps.size(), 4 * n) << name;
    const TaskPlan q = TaskPlanner(no_put).plan(a);
    EXPECT_EQ(q.disassembly.steps.size() + q.assembly.steps.size(), 2 * n) << name;
  }
}

// Each assembly step is its component's disassembly step inverted: the parts the assembly puts
// back in another order (the valve's hose, the panel's screws) touch no wave-mate.
TEST(ScenarioPlan, AssemblyInvertsEachRemoval) {
  for (const char* name : {"peg_in_hole", "panel", "cooling_lubricant", "valve"}) {
    const TaskPlan p = TaskPlanner().plan(scenario(name));
    const auto& d = p.disassembly.steps;
    const auto& as = p.assembly.steps;
    ASSERT_EQ(d.size(), as.size());
    EXPECT_EQ(p.assembly.sense, PlanSense::kAssembly);
    for (std::size_t k = 0; k < as.size(); ++k) {
      const auto x = std::find_if(d.begin(), d.end(), [&](const PlanStep& s) {
        return s.component == as[k].component && s.mp == as[k].mp;
      });
      ASSERT_NE(x, d.end()) << name << ": assembly step " << k;
      EXPECT_EQ(as[k].tool, x->tool);
      EXPECT_EQ(as[k].direction_W, -x->direction_W);
      EXPECT_EQ(as[k].travel, x->travel);
      EXPECT_EQ(as[k].pitch, x->pitch);
    }
  }
}

TEST(Observations, AbsentHoseIsLeftOutOfThePlan) {
  const model::Assembly a = scenario("valve");
  Observations o;
  o.absent = {index(a, "hose")};
  const TaskPlan p = TaskPlanner().plan(a, o);
  ASSERT_TRUE(p.complete());
  EXPECT_FALSE(p.initial[index(a, "hose")].present);
  EXPECT_EQ(p.disassembly.steps.size(), 6u);
  for (const PlanStep& s : p.disassembly.steps) EXPECT_NE(s.component, index(a, "hose"));
}

// A base observed tilted by 30° about x carries its bore along: the peg leaves along the tilted
// axis R·z = (0, −sin 30°, cos 30°).
TEST(Observations, DisplacedBaseTiltsThePullDirection) {
  const model::Assembly a = scenario("peg_in_hole");
  const std::size_t block = index(a, "block");
  const Eigen::AngleAxisd tilt(M_PI / 6, Vector3::UnitX());
  Observations o;
  o.displaced = {{block, Pose(a.X_WC(block)).rotate(tilt)}};
  const TaskPlan p = TaskPlanner().plan(a, o);
  ASSERT_EQ(p.disassembly.steps.size(), 2u);
  EXPECT_EQ(p.disassembly.steps[0].mp, Mp::kPull);
  EXPECT_LT((p.disassembly.steps[0].direction_W - Vector3(0, -0.5, std::sqrt(3) / 2)).norm(),
            1e-12);
}

// The interpreter's "replan around": screw_1 will not turn. Everything else that can come out
// does; the block stays, held by screw_1's head and bore (removing screw_1 alone would free it).
TEST(Replan, AroundAStuckScrew) {
  const model::Assembly a = scenario("valve");
  PlanRequest r;
  r.unremovable = {index(a, "screw_1")};
  const TaskPlan p = TaskPlanner().plan(a, {}, r);
  EXPECT_FALSE(p.complete());
  ASSERT_EQ(p.disassembly.steps.size(), 4u) << describe(a, p.disassembly);
  for (const PlanStep& s : p.disassembly.steps) {
    EXPECT_TRUE(s.component == index(a, "screw_2") || s.component == index(a, "hose"));
  }
  ASSERT_EQ(p.left.size(), 2u);
  const std::vector<Blockage> blocked = p.blocked();
  ASSERT_EQ(blocked.size(), 1u);
  EXPECT_EQ(blocked[0].component, index(a, "valve"));
  std::vector<std::string> names;
  for (const std::size_t k : blocked[0].contacts) names.push_back(a.contact(k).name);
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("screw_1_head", "screw_1_bore"));
  EXPECT_THAT(describe_blockage(a, p), ::testing::HasSubstr("'valve' held by"));
}

// Mid-task with the screwdriver on the flange and both screws in storage: no tool change is
// counted for the first step any more, which is the gripper's hose.
TEST(Replan, FromAStateWithScrewsRemoved) {
  const model::Assembly a = scenario("valve");
  PlanRequest r;
  r.already_removed = {index(a, "screw_1"), index(a, "screw_2")};
  r.current_tool = ToolKind::kScrewdriver;
  const TaskPlan p = TaskPlanner().plan(a, {}, r);
  ASSERT_TRUE(p.complete());
  ASSERT_EQ(p.disassembly.steps.size(), 4u);
  EXPECT_EQ(p.disassembly.steps[0].component, index(a, "hose"));
  EXPECT_EQ(p.disassembly.steps[2].component, index(a, "valve"));
}

TEST(PlanningErrors, InterlockedAssemblyNamesComponentsAndContacts) {
  const model::Assembly a =
      model::load_assembly(std::filesystem::path(MAINTBOT_TEST_DATA_DIR) / "interlocked.yaml");
  const TaskPlan p = TaskPlanner().plan(a);
  EXPECT_FALSE(p.complete());
  EXPECT_TRUE(p.disassembly.steps.empty());
  ASSERT_EQ(p.blocked().size(), 2u);
  const std::string why = describe_blockage(a, p);
  EXPECT_THAT(why, ::testing::StartsWith("interlocked assembly: 2 components cannot be removed"));
  for (const char* s : {"'plate_a'", "'plate_b'", "'a_tab_over_b'", "'b_tab_over_a'"}) {
    EXPECT_THAT(why, ::testing::HasSubstr(s));
  }
  EXPECT_THAT(why, ::testing::Not(::testing::HasSubstr("a_on_frame")));  // it does not block
}

TEST(PlanningErrors, BadIndicesAndMissingToolsThrow) {
  const model::Assembly a = scenario("valve");
  Observations o;
  o.absent = {99};
  EXPECT_THROW((void)TaskPlanner().plan(a, o), InputError);
  PlanRequest r;
  r.unremovable = {5};
  EXPECT_THROW((void)TaskPlanner().plan(a, {}, r), InputError);
  model::AssemblyData data = a.data();
  std::erase_if(data.tools, [](const model::Tool& t) { return t.kind == ToolKind::kScrewdriver; });
  const model::Assembly no_driver(std::move(data));
  EXPECT_THROW((void)TaskPlanner().plan(no_driver), ScenarioError);
}

}  // namespace
}  // namespace maintbot::planning
