// Perception and path planning in the run (issue 8): the trial perceives the simulated cell from
// rendered depth frames, the planner follows what it sees (a missing screw left out, a displaced
// part at its observed pose), and transfers avoid a box that only the voxel map knows about.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/experiments/survey.hpp"
#include "maintbot/execution/transfer_planner.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/experiments/variant.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Issue 8's localization target.
constexpr double kMaxPositionError = 0.002;
constexpr double kMaxAngleError = 1.0 * kDeg;

model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

std::string arm() { return sim::default_arm_mjcf_path(); }

const ComponentPerception& perceived(const TrialRecord& r, const std::string& name) {
  const auto it = std::find_if(r.perception.components.begin(), r.perception.components.end(),
                               [&](const ComponentPerception& c) { return c.component == name; });
  EXPECT_NE(it, r.perception.components.end()) << name;
  return *it;
}

// Perceives and plans one trial of `name` (rendered perception), without executing it.
TrialRecord perceive_and_plan(const std::string& name, std::uint64_t seed,
                              std::string variant = "") {
  TrialOptions options;
  options.arm_mjcf = arm();
  options.seed = seed;
  options.variant = std::move(variant);
  options.execute = false;
  return run_trial(scenario(name), options);
}

void print_perception(const TrialRecord& r) {
  std::printf("perception: %d frames, coverage %.2f, %.2f s of motion, %.0f ms (ICP %.0f ms)\n",
              r.perception.frames, r.perception.coverage, r.perception.motion_time_s,
              r.perception.compute_ms, r.perception.localization_ms);
  for (const ComponentPerception& c : r.perception.components) {
    std::printf("  %-10s %-10s %s %.2f mm %.2f deg\n", c.component.c_str(), c.status.c_str(),
                c.in_world ? "in world" : "gone    ", 1e3 * c.position_error, c.angle_error / kDeg);
  }
}

TEST(Variant, MissingScrewTurnsTheValveAboutTheOtherScrew) {
  const model::Assembly prior = scenario("valve");
  const ScenarioVariant v = missing_screw_variant(prior);
  const std::size_t screw_1 = *prior.find_component("screw_1");
  const std::size_t screw_2 = *prior.find_component("screw_2");
  const std::size_t valve = *prior.find_component("valve");
  const std::size_t hose = *prior.find_component("hose");
  EXPECT_EQ(v.absent, std::vector<std::size_t>{screw_1});
  EXPECT_EQ(v.displaced, valve);
  const model::Assembly world = apply_variant(prior, v);
  EXPECT_FALSE(world.find_component("screw_1").has_value());
  const auto X = [&](std::size_t i) {
    return world.X_WC(*world.find_component(prior.component(i).name));
  };
  // 6 degrees about screw_2's axis, 30 mm from the block's centre: the centre moves
  // 2 · 30 mm · sin 3° = 3.14 mm, screw_2 stays on its thread, the hose rides in its port.
  EXPECT_NEAR(rotation_angle(X(valve), prior.X_WC(valve)), 6.0 * kDeg, 1e-9);
  EXPECT_NEAR(translation_distance(X(valve), prior.X_WC(valve)), 0.06 * std::sin(3.0 * kDeg), 1e-9);
  EXPECT_LT(translation_distance(X(screw_2), prior.X_WC(screw_2)), 1e-12);
  EXPECT_NEAR(translation_distance(X(hose), prior.X_WC(hose)), 0.06 * std::sin(3.0 * kDeg), 1e-9);
  EXPECT_THROW((void)missing_screw_variant(scenario("peg_in_hole")), InputError);
}

// A screw perceived tilted 5 degrees in its thread (beyond the model's 1-degree tolerance):
// the trial's verdict names the three contacts the pose contradicts, with the angle, instead of
// an exception out of fusion; the valve turned 6 degrees about z contradicts none.
TEST(PerceivedTrial, ScrewSeenTiltedInItsThreadIsAPlanningOutcomeNamingItsContacts) {
  const model::Assembly prior = scenario("valve");
  perception::Observation o;
  o.component = *prior.find_component("screw_1");
  o.name = "screw_1";
  o.status = perception::ComponentStatus::kDisplaced;
  o.X_WC_prior = prior.X_WC(o.component);
  o.X_WC = o.X_WC_prior;
  o.X_WC.linear() =
      Eigen::AngleAxisd(5.0 * kDeg, Vector3::UnitX()).toRotationMatrix() * o.X_WC_prior.linear();
  std::string verdict;
  ASSERT_NO_THROW(verdict = contradicted_contacts(prior, std::vector{o}));
  std::printf("%s\n", verdict.c_str());
  for (const char* contact : {"'screw_1_thread' (screw_1 / manifold) off by 5.0 deg",
                              "'screw_1_head' (screw_1 / valve) off by 5.0 deg",
                              "'screw_1_bore' (screw_1 / valve) off by 5.0 deg"}) {
    EXPECT_NE(verdict.find(contact), std::string::npos) << contact;
  }
  o.component = *prior.find_component("valve");
  o.name = "valve";
  o.X_WC_prior = prior.X_WC(o.component);
  o.X_WC = o.X_WC_prior;
  o.X_WC.linear() =
      Eigen::AngleAxisd(6.0 * kDeg, Vector3::UnitZ()).toRotationMatrix() * o.X_WC_prior.linear();
  EXPECT_EQ(contradicted_contacts(prior, std::vector{o}), "");
}

// The valve with a screw missing and the block turned 6 degrees (beyond its 2-degree prior
// uncertainty) on top of the randomized work-piece pose: perception must report the screw absent
// (inlier test of its expected surface) and the block displaced, at its true pose within issue
// 8's 2 mm / 1 degree, and the plan must leave the screw out.
TEST(PerceivedTrial, MissingScrewIsLeftOutOfThePlanAndTheTurnedValveIsFound) {
  const TrialRecord r = perceive_and_plan("valve", 5, std::string(kMissingScrewVariant));
  print_perception(r);
  std::string plan;
  for (const std::string& c : r.plan) plan += " " + c;
  std::printf("plan:%s (%s)\n", plan.c_str(), r.variant.c_str());
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(std::count(r.plan.begin(), r.plan.end(), "screw_1"), 0);
  EXPECT_EQ(std::count(r.plan.begin(), r.plan.end(), "screw_2"), 1);
  EXPECT_EQ(std::count(r.plan.begin(), r.plan.end(), "valve"), 1);
  const ComponentPerception& screw = perceived(r, "screw_1");
  EXPECT_FALSE(screw.in_world);
  EXPECT_EQ(screw.status, "absent");
  const ComponentPerception& valve = perceived(r, "valve");
  EXPECT_EQ(valve.status, "displaced");
  EXPECT_LT(valve.position_error, kMaxPositionError);
  EXPECT_LT(valve.angle_error, kMaxAngleError);
  EXPECT_EQ(perceived(r, "screw_2").status, "present");
}

// The nominal valve at a randomized pose: every removable component found where it is.
TEST(PerceivedTrial, RandomizedValveIsLocalizedWithinTwoMillimetresAndOneDegree) {
  const TrialRecord r = perceive_and_plan("valve", 2);
  print_perception(r);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.plan.size(), 4u);  // both screws, the hose, the valve
  EXPECT_LT(r.perception.max_position_error, kMaxPositionError);
  EXPECT_LT(r.perception.max_angle_error, kMaxAngleError);
  EXPECT_GE(r.perception.frames, 2);
  EXPECT_GT(r.perception.motion_time_s, 0.0);  // the arm really moved to its views
}

// The screwdriver's bit engages a head within 1 mm of its axis (sim): a valve screw's head, seen
// past the block's top, leaves a handful of samples at the pose the block's registration implies,
// and the prior start kept instead was 1.4 mm off for this seed (the bit then spun beside the
// head through every retry). Every screw must be within the bit's reach.
TEST(PerceivedTrial, ValveScrewsAreLocalizedWithinTheBitsReach) {
  const TrialRecord r = perceive_and_plan("valve", 3002);
  print_perception(r);
  ASSERT_TRUE(r.success) << r.reason;
  for (const char* screw : {"screw_1", "screw_2"}) {
    EXPECT_EQ(perceived(r, screw).status, "present") << screw;
    EXPECT_LT(perceived(r, screw).position_error, 0.001) << screw;
  }
}

// The panel without screw_1 and its plate turned 6 degrees about screw_2: at screw_1's place the
// camera sees the plate's top 4 mm below where the head's top would be. ICP slid the head 1.6 mm
// down into the plate, where its top lay within the depth tolerance of the plate's, and called it
// present (an interlocked plan followed); a fit may not sink a part into the one it rests on.
TEST(PerceivedTrial, MissingPanelScrewIsAbsentNotFoundSunkInThePlate) {
  const TrialRecord r = perceive_and_plan("panel", 3, std::string(kMissingScrewVariant));
  print_perception(r);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(perceived(r, "screw_1").status, "absent");
  EXPECT_EQ(perceived(r, "plate").status, "displaced");
  EXPECT_EQ(perceived(r, "screw_2").status, "present");
  EXPECT_EQ(std::count(r.plan.begin(), r.plan.end(), "screw_1"), 0);
}

// A present panel screw: ICP tilted its head 11.9 degrees in its thread at no cost in fit (seed
// 1016), and the trial ended on the contacts that pose contradicts. A fit may not tilt a part's
// axis more than 4 degrees off the registered neighbour's it sits in.
TEST(PerceivedTrial, APanelScrewIsNotSeenTiltedInItsThread) {
  const TrialRecord r = perceive_and_plan("panel", 1016);
  print_perception(r);
  ASSERT_TRUE(r.success) << r.reason;
  for (const char* screw : {"screw_1", "screw_2"}) {
    EXPECT_EQ(perceived(r, screw).status, "present") << screw;
    EXPECT_LT(perceived(r, screw).angle_error, kMaxAngleError) << screw;
    EXPECT_LT(perceived(r, screw).position_error, 0.001) << screw;
  }
}

// The noise model stays available and reports the variant from the ground truth.
TEST(PerceivedTrial, NoiseModelKnowsTheVariantFromTheTruth) {
  TrialOptions options;
  options.arm_mjcf = arm();
  options.perception = PerceptionMode::kNoiseModel;
  options.variant = std::string(kMissingScrewVariant);
  options.execute = false;
  const TrialRecord r = run_trial(scenario("valve"), options);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(perceived(r, "screw_1").status, "absent");
  EXPECT_EQ(perceived(r, "valve").status, "displaced");
  EXPECT_EQ(r.perception.frames, 0);
}

// The first transfer of a screw's disassembly: fetch the screwdriver from its rack slot, then
// rough positioning from the rack to above the screw, in a cell with a box standing where the
// straight joint-space transfer carries the bit.
skills::SkillPrimitive get_tool(const model::Assembly& a, std::size_t tool) {
  skills::SkillPrimitive ap;
  ap.kind = skills::ApKind::kGetTool;
  ap.name = "getTool";
  ap.hm.control = skills::all_axes(skills::ControlMode::kPos);
  ap.hm.X_WG = a.tools()[tool].X_WR;
  ap.tau.tool = tool;
  ap.tau.cmd = skills::ToolCmd::kAttach;
  ap.tau.at_end = true;
  ap.lambda.success = {{skills::PredicateKind::kToolDone, 2, 0.0, 0.0, 0.0}};
  ap.lambda.timeout = 40.0;
  return ap;
}

// 0.04 m above screw_1's head, the bit pointing down.
skills::SkillPrimitive rough_pos_above_screw(const model::Assembly& a) {
  const std::size_t screw = *a.find_component("screw_1");
  skills::SkillPrimitive ap;
  ap.kind = skills::ApKind::kRoughPos;
  ap.name = "roughPos";
  ap.hm.control = skills::all_axes(skills::ControlMode::kPos);
  ap.hm.X_WG = translated(a.X_WC(screw) * a.component(screw).grasps[0].X_CG, Vector3(0, 0, 0.04));
  ap.lambda.success = {{skills::PredicateKind::kPoseReached, 2, 0.0, 5e-4, 0.01}};
  ap.lambda.timeout = 30.0;
  return ap;
}

struct TransferRun {
  bool arrived = false;  // both APs succeeded
  std::string detail;
  int contact_cycles = 0;     // control cycles in which the arm or its tool touched the box
  std::vector<Vector3> p_WT;  // the bit tip during the rough positioning
  Pose X_WT_end = Pose::Identity();
  std::vector<execution::PathQuery> queries;
};

// Runs getTool + roughPos in the valve cell with `box` (if any), the transfers planned on the
// perceived map when `planned`.
TransferRun run_transfers(const model::Assembly& a, const std::optional<execution::KnownBox>& box,
                          bool planned) {
  model::AssemblyData d = a.data();
  if (box) {
    model::Component c;
    c.name = "obstacle_1";
    c.kind = model::ComponentKind::kBase;
    c.mass = 1.0;
    c.shape.type = model::ShapeType::kBox;
    c.shape.box_size = box->size;
    c.X_AC = d.X_WA.inverse() * box->X_WB;
    d.components.push_back(c);
  }
  const sim::CellDescription cell = sim::build_cell(model::Assembly(d), arm());
  sim::SimulatedRobot robot(cell);
  std::vector<Pose> X_KT;
  for (const sim::ToolLayout& l : cell.layout.tools) X_KT.push_back(l.X_KT);
  const robot::SerialChain chain = sim::load_arm_kinematics(arm());
  std::shared_ptr<execution::TransferPlanner> planner;
  if (planned) {
    SurveyOptions survey_options;
    survey_options.seed = 3;
    const SurveyResult seen = survey(robot, chain, a, plan_survey(a), survey_options);
    std::printf("survey: %zu frames, coverage %.2f, %.0f ms\n", seen.frames, seen.coverage,
                seen.compute_ms);
    for (std::size_t t = 0; t < a.tools().size(); ++t) {
      seen.map->clear(execution::bounds_of(execution::parked_tool_box(a.tools()[t], X_KT[t]), 0.015));
    }
    if (box) {
      const perception::VoxelCounts seen_box = seen.map->count(execution::bounds_of(*box, 0.0));
      std::printf("box voxels: %zu occupied, %zu free, %zu unknown\n", seen_box.occupied,
                  seen_box.free, seen_box.unknown);
      EXPECT_GT(seen_box.occupied, 100u);  // the survey saw it: nothing else tells the planner
    }
    execution::TransferPlannerOptions options;
    options.path.velocity_scale = 0.5;
    planner = std::make_shared<execution::TransferPlanner>(chain, seen.map, options);
  }
  execution::RobotExecutor executor(a, robot, execution::make_profile("fast"), X_KT);
  executor.set_transfer_planner(planner);
  const std::string obstacle = box ? "c_obstacle_1" : "";
  TransferRun run;
  bool rough = false;
  const auto touching = [&] { return box && !robot.truth().contacts_of(obstacle).empty(); };
  const auto print_contacts = [&](const char* when) {
    const Vector3 p = robot.tcp_pose().translation();
    for (const std::string& pair : robot.truth().contacts_of(obstacle)) {
      std::printf("%s at t %.3f: %s, tcp (%.3f %.3f %.3f)\n", when, robot.time_s(), pair.c_str(),
                  p.x(), p.y(), p.z());
    }
  };
  executor.set_observer([&](const execution::CycleSample& sample) {
    if (touching()) {
      ++run.contact_cycles;
      print_contacts(rough ? "touch (rough AP)" : "touch (getTool AP)");
    }
    if (rough) run.p_WT.push_back(sample.X_WT.translation());
  });
  skills::WorldState world = skills::WorldState::nominal(a, robot.tcp_pose());
  const std::size_t screwdriver = *a.find_tool(model::ToolKind::kScrewdriver);
  skills::ApResult r = executor.execute(get_tool(a, screwdriver), world);
  if (touching()) ++run.contact_cycles;  // a guard stop ends the AP before its observer call
  std::printf("getTool: %s at %.2f s\n", r.detail.c_str(), robot.time_s());
  if (r.outcome == skills::ApOutcome::kSuccess) {
    world.robot.X_WT = r.X_WT;
    world.robot.mounted_tool = r.mounted_tool;
    rough = true;
    r = executor.execute(rough_pos_above_screw(a), world);
    if (touching()) ++run.contact_cycles;
    std::printf("roughPos: %s at %.2f s\n", r.detail.c_str(), robot.time_s());
    if (box) print_contacts("  touching");
  }
  run.arrived = r.outcome == skills::ApOutcome::kSuccess;
  run.detail = r.detail;
  run.X_WT_end = robot.tcp_pose();
  if (planner) run.queries = planner->queries();
  return run;
}

TEST(PlannedTransfer, BoxBetweenTheRackAndTheWorkPieceIsAvoided) {
  const model::Assembly a = scenario("valve");
  // Where the straight joint-space transfer carries the bit: halfway along its path.
  const TransferRun free_run = run_transfers(a, std::nullopt, false);
  ASSERT_TRUE(free_run.arrived) << free_run.detail;
  const Vector3 p_mid = free_run.p_WT[free_run.p_WT.size() / 2];
  execution::KnownBox box;
  box.size = Vector3(0.08, 0.08, p_mid.z() + 0.03);
  box.X_WB.translation() = Vector3(p_mid.x(), p_mid.y(), 0.5 * box.size.z());
  std::printf("box %.2f m tall at (%.3f, %.3f)\n", box.size.z(), p_mid.x(), p_mid.y());

  // The straight transfers run into it: the box is in the way.
  const TransferRun straight = run_transfers(a, box, false);
  EXPECT_GT(straight.contact_cycles, 0);
  EXPECT_FALSE(straight.arrived);

  // The planned ones go around it and arrive where the straight one would have.
  const TransferRun planned = run_transfers(a, box, true);
  for (const execution::PathQuery& q : planned.queries) {
    std::printf("path query: %s, %.1f ms, %zu checks, %.2f s of motion %s\n", q.method.c_str(),
                q.planning_time_ms, q.collision_checks, q.duration_s, q.reason.c_str());
    EXPECT_TRUE(q.success) << q.reason;
  }
  EXPECT_EQ(planned.queries.size(), 2u);  // one transfer per AP
  EXPECT_TRUE(planned.arrived) << planned.detail;
  EXPECT_EQ(planned.contact_cycles, 0);
  EXPECT_LT(translation_distance(planned.X_WT_end, free_run.X_WT_end), 0.002);
}

}  // namespace
}  // namespace maintbot::experiments
