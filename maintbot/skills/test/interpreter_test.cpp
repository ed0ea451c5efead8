#include "maintbot/skills/interpreter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "maintbot/model/loader.hpp"
#include "maintbot/skills/dry_run.hpp"

namespace maintbot::skills {
namespace {

using planning::Mp;
using planning::Plan;
using planning::PlanSense;
using planning::PlanStep;

model::Assembly load(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

PlanStep step(const model::Assembly& a, Mp mp, const char* component, model::ToolKind tool,
              double travel = 0.0, double pitch = 0.0) {
  PlanStep s;
  s.mp = mp;
  s.component = *a.find_component(component);
  s.tool = tool;
  s.direction_W = Vector3::UnitZ();
  s.travel = travel;
  s.pitch = pitch;
  return s;
}

// The valve disassembly as the planner gives it: both screws, the hose, the block.
Plan valve_disassembly(const model::Assembly& a) {
  using model::ToolKind;
  return {PlanSense::kDisassembly,
          {step(a, Mp::kTwist, "screw_1", ToolKind::kScrewdriver, 0.008, 0.0007),
           step(a, Mp::kTwist, "screw_2", ToolKind::kScrewdriver, 0.008, 0.0007),
           step(a, Mp::kPull, "hose", ToolKind::kGripper, 0.012),
           step(a, Mp::kMove, "valve", ToolKind::kGripper)}};
}

std::vector<std::string> names(const RunResult& r) {
  std::vector<std::string> out;
  for (const ApRecord& rec : r.log) out.push_back(rec.ap.name);
  return out;
}

Pose home() { return pose_from_xyz_rpy(Vector3(0.3, 0.0, 0.4), Vector3(3.14159265, 0, 0)); }

SkillParameters home_parameters() {
  SkillParameters p;
  p.X_WT_home = home();
  return p;
}

// What most tests start from: a scenario's interpreter, the nominal executor, the world as the
// model has it and the robot at home.
struct Bench {
  explicit Bench(const char* scenario)
      : a(load(scenario)),
        interpreter(a, home_parameters()),
        executor(a),
        world(WorldState::nominal(a, home())) {}
  const model::Assembly a;
  const Interpreter interpreter;
  NominalExecutor executor;
  WorldState world;

  RunResult run(const Plan& plan) { return interpreter.run(plan, executor, world); }
};

// What a scripted AP returns instead of its nominal result: it ended with `signal`.
ApResult scripted_failure(ApResult::Signal signal, std::string detail = {},
                          ApOutcome outcome = ApOutcome::kFailed) {
  ApResult r;
  r.outcome = outcome;
  r.signal = signal;
  r.detail = std::move(detail);
  return r;
}

TEST(Interpreter, PaperFig5SingleTwistDecomposesIntoTheWalkedThroughSequence) {
  // Section V-D: twist(screwdriver, S) from an empty flange. (9) true → getTool; (14) false;
  // (11) and (12) true → rough and fine positioning; the screwing process; (11) to the storage;
  // (13) putObj; the release move (11); (10) putTool.
  Bench bench("valve");
  const model::Assembly& a = bench.a;
  const WorldState& world = bench.world;
  const RunResult r =
      bench.run({PlanSense::kDisassembly,
                 {step(a, Mp::kTwist, "screw_1", model::ToolKind::kScrewdriver, 0.008, 0.0007)}});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_THAT(names(r),
              ::testing::ElementsAre("getTool", "roughPos", "finePos", "approach", "engage", "turn",
                                     "retract", "roughPos", "putObj", "release", "putTool"));
  EXPECT_EQ(r.log[0].ap.rule.substr(0, 3), "(9)");
  EXPECT_EQ(r.log[1].ap.rule.substr(0, 4), "(11)");
  EXPECT_EQ(r.log[2].ap.rule.substr(0, 4), "(12)");
  EXPECT_EQ(r.log[8].ap.rule.substr(0, 4), "(13)");
  EXPECT_EQ(r.log[10].ap.rule.substr(0, 4), "(10)");
  // eq. (7) and (8): rough positioning in the world frame, all pos; fine in rgbd, all vsc.
  EXPECT_EQ(r.log[1].ap.hm.frame, TaskFrame::kWorld);
  EXPECT_EQ(r.log[1].ap.hm.control, all_axes(ControlMode::kPos));
  EXPECT_EQ(r.log[2].ap.hm.frame, TaskFrame::kRgbd);
  EXPECT_EQ(r.log[2].ap.hm.control, all_axes(ControlMode::kVsc));
  EXPECT_EQ(r.log[2].ap.hm.features_des.size(), 4u);  // four point features
  // The screw ends at its storage place, the tool back in the rack.
  const std::size_t s = *a.find_component("screw_1");
  EXPECT_EQ(world.objects[s].status, ObjectStatus::kStored);
  EXPECT_LT(translation_distance(world.objects[s].X_WC, *a.component(s).X_WS), 1e-9);
  EXPECT_FALSE(world.robot.mounted_tool.has_value());
  EXPECT_FALSE(world.robot.held_object.has_value());
}

TEST(Interpreter, EveryApCarriesATimeoutAndItsStopCondition) {
  Bench bench("valve");
  auto& [a, interpreter, executor, world] = bench;
  const RunResult r = interpreter.run(valve_disassembly(a), executor, world);
  ASSERT_TRUE(r.success) << r.reason;
  for (const ApRecord& rec : r.log) {
    EXPECT_GT(rec.ap.lambda.timeout, 0.0) << rec.ap.name;
    EXPECT_FALSE(rec.ap.lambda.success.empty()) << rec.ap.name;
    EXPECT_FALSE(rec.ap.rule.empty()) << rec.ap.name;
  }
}

int count(const RunResult& r, const std::string& name) {
  return static_cast<int>(std::count_if(r.log.begin(), r.log.end(),
                                        [&](const ApRecord& rec) { return rec.ap.name == name; }));
}

TEST(Interpreter, ValveProgramFetchesTheScrewdriverOnceAndChangesToolOnce) {
  Bench bench("valve");
  auto& [a, interpreter, executor, world] = bench;
  const RunResult dis = interpreter.run(valve_disassembly(a), executor, world);
  ASSERT_TRUE(dis.success) << dis.reason;
  // getTool(screwdriver), putTool(screwdriver), getTool(gripper), putTool(gripper).
  EXPECT_EQ(count(dis, "getTool"), 2);
  EXPECT_EQ(count(dis, "putTool"), 2);
  const std::size_t screwdriver = *a.find_tool(model::ToolKind::kScrewdriver);
  const std::size_t gripper = *a.find_tool(model::ToolKind::kGripper);
  std::vector<std::optional<std::size_t>> changes;
  for (const ApRecord& rec : dis.log) {
    if (rec.ap.kind == ApKind::kGetTool) changes.push_back(rec.ap.tau.tool);
  }
  EXPECT_THAT(changes, ::testing::ElementsAre(screwdriver, gripper));
  EXPECT_EQ(dis.log.back().ap.name, "putTool");  // the tool is put back at the end
  EXPECT_EQ(count(dis, "putObj"), 4);            // every component to its storage
  for (std::size_t c = 0; c < a.components().size(); ++c) {
    if (!a.component(c).is_base()) {
      EXPECT_EQ(world.objects[c].status, ObjectStatus::kStored);
    }
  }

  // The assembly half mirrors it: gripper first (valve, hose), then the screwdriver.
  const RunResult as = interpreter.run(planning::inverse(valve_disassembly(a)), executor, world);
  ASSERT_TRUE(as.success) << as.reason;
  changes.clear();
  for (const ApRecord& rec : as.log) {
    if (rec.ap.kind == ApKind::kGetTool) changes.push_back(rec.ap.tau.tool);
  }
  EXPECT_THAT(changes, ::testing::ElementsAre(gripper, screwdriver));
  EXPECT_EQ(count(as, "getObj"), 4);  // (14): every component fetched from its storage
  EXPECT_EQ(count(as, "putObj"), 0);
  EXPECT_EQ(as.log.back().ap.name, "putTool");
  // Everything is back where the model says, within 1 µm in the nominal world.
  for (std::size_t c = 0; c < a.components().size(); ++c) {
    EXPECT_LT(translation_distance(world.objects[c].X_WC, a.X_WC(c)), 1e-6) << a.component(c).name;
    EXPECT_EQ(world.objects[c].status, ObjectStatus::kInPlace) << a.component(c).name;
  }
}

// Fine positioning servoes on the widest marker set among the part and the partners that stay:
// a screw's 5 mm head markers lose to the 70 mm of the valve block it sits in, the valve block
// servoes on itself, a held part never, and in assembly the partner is the target.
TEST(Interpreter, ServoTargetIsTheWidestMarkerSetThatStays) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  WorldState world = WorldState::nominal(a, home());
  const std::size_t valve = *a.find_component("valve");
  const std::size_t screw = *a.find_component("screw_1");
  using planning::PlanSense;
  EXPECT_EQ(interpreter.servo_target(screw, PlanSense::kDisassembly, world), valve);
  EXPECT_EQ(interpreter.servo_target(valve, PlanSense::kDisassembly, world), valve);
  // Lifted off at the end of its disassembly: hose and screws stored, the valve in the gripper;
  // the manifold, its only partner left, has no markers.
  for (const char* name : {"hose", "screw_1", "screw_2"}) {
    world.objects[*a.find_component(name)].status = ObjectStatus::kStored;
  }
  world.objects[valve].status = ObjectStatus::kHeld;
  EXPECT_EQ(interpreter.servo_target(valve, PlanSense::kDisassembly, world), std::nullopt);
  world.objects[valve].status = ObjectStatus::kInPlace;
  world.objects[screw].status = ObjectStatus::kStored;
  EXPECT_EQ(interpreter.servo_target(screw, PlanSense::kAssembly, world), valve);
}

TEST(Interpreter, ModeTimesAddUpToTheLoggedDuration) {
  Bench bench("valve");
  auto& [a, interpreter, executor, world] = bench;
  const RunResult r = interpreter.run(valve_disassembly(a), executor, world);
  EXPECT_NEAR(r.times.total(), r.log.back().t_end, 1e-9);
  EXPECT_GT(r.times.vsc, 0.0);   // four finePos
  EXPECT_GT(r.times.ftc, 0.0);   // engaging, turning, placing
  EXPECT_GT(r.times.idle, 0.0);  // tool changes and grasps
}

TEST(Interpreter, CapIsUnscrewedInRepeatedGripperStrokes) {
  // Two turns of thread (6 mm at 3 mm pitch) = 4π rad = 12.57 rad; strokes of 3.0 rad (below π,
  // inside the wrist's ±120°) → 5 strokes (4 × 3.0 + 0.57), with four regrips between them.
  Bench bench("cooling_lubricant");
  const model::Assembly& a = bench.a;
  const RunResult r =
      bench.run({PlanSense::kDisassembly,
                 {step(a, Mp::kTwist, "cap", model::ToolKind::kGripper, 0.006, 0.003)}});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(count(r, "turn"), 5);
  EXPECT_EQ(count(r, "rotate_back"), 4);
  EXPECT_EQ(bench.world.objects[*a.find_component("cap")].status, ObjectStatus::kStored);
}

TEST(Interpreter, AWiderWristTurnsFewerStrokesEachAskedBeyondPiAndEndingWhereThePartComesFree) {
  // A wrist whose strokes are 5.6 rad (the Panda's ±2.9 rad less the margins): 12.57 rad in
  // 5.6 + 5.6 + 1.37, with two regrips. Each stroke and each way back carries its signed turn,
  // since its goal pose alone reads 5.6 rad as −0.68 rad.
  const model::Assembly a = load("cooling_lubricant");
  SkillParameters parameters = home_parameters();
  parameters.turn_stroke = 5.6;
  parameters.wrist_rate = 1.4;
  const Interpreter interpreter(a, parameters);
  NominalExecutor executor(a);
  WorldState world = WorldState::nominal(a, home());
  const RunResult r = interpreter.run(
      {PlanSense::kDisassembly,
       {step(a, Mp::kTwist, "cap", model::ToolKind::kGripper, 0.006, 0.003)}},
      executor, world);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(count(r, "turn"), 3);
  EXPECT_EQ(count(r, "rotate_back"), 2);
  std::vector<double> turns, backs;
  for (const ApRecord& rec : r.log) {
    if (rec.ap.name == "rotate_back") backs.push_back(rec.ap.hm.turn);
    if (rec.ap.name != "turn") continue;
    turns.push_back(rec.ap.hm.turn);
    // Its time-out grows with its angle at the wrist's rate.
    EXPECT_NEAR(rec.ap.lambda.timeout, parameters.timeout_contact + std::abs(rec.ap.hm.turn) / 1.4,
                1e-9);
    // It ends where the part has moved 4 mm beyond its thread's rise: it came free.
    const double rise = std::abs(rec.ap.hm.turn) / (2.0 * std::numbers::pi) * 0.003;
    bool free_travel = false;
    for (const Predicate& p : rec.ap.lambda.success) {
      free_travel = free_travel ||
                    (p.kind == PredicateKind::kTravelled && std::abs(p.tolerance - rise - 0.004) < 1e-9);
    }
    EXPECT_TRUE(free_travel);
  }
  ASSERT_EQ(turns.size(), 3u);
  ASSERT_EQ(backs.size(), 2u);
  EXPECT_NEAR(std::abs(turns[0]), 5.6, 1e-9);
  EXPECT_NEAR(std::abs(turns[1]), 5.6, 1e-9);
  EXPECT_NEAR(std::abs(turns[2]), 4.0 * std::numbers::pi - 11.2, 1e-9);
  for (double t : turns) EXPECT_GT(t * turns[0], 0.0);  // every stroke the same way round
  for (double b : backs) EXPECT_NEAR(b, -std::copysign(5.6, turns[0]), 1e-9);
}

TEST(Interpreter, FailedFinePositioningIsRetriedAfterReLocalization) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  NominalExecutor executor(a);
  int fine_seen = 0;
  executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.kind != ApKind::kFinePos || fine_seen++ > 0) return std::nullopt;
    ApResult fail = scripted_failure(ApResult::Signal::kFeaturesLost,
                                     "two of four markers occluded", ApOutcome::kTimeout);
    fail.times.vsc = 5.0;
    return fail;
  });
  WorldState world = WorldState::nominal(a, home());
  const Plan plan{PlanSense::kDisassembly,
                  {step(a, Mp::kTwist, "screw_1", model::ToolKind::kScrewdriver, 0.008, 0.0007)}};
  const RunResult r = interpreter.run(plan, executor, world);
  ASSERT_TRUE(r.success) << r.reason;
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].cause, FailureCause::kSenseAndControl);
  EXPECT_EQ(r.failures[0].recovery, "re-perceive and re-approach");
  EXPECT_EQ(count(r, "finePos"), 2);
  EXPECT_EQ(count(r, "getTool"), 1);  // the retry re-enters at the move, not at the tool
}

// A disassembly followed by its inverse assembly: the tool the assembly starts with (the one
// that took the last part off) stays on the flange, rule (10) with the next work's tool; without
// it the last step puts the tool away, as the paper's rule has it for the end of a plan.
TEST(Interpreter, TheToolTheNextWorkStartsWithStaysOnTheFlange) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  const Plan plan = valve_disassembly(a);
  for (const bool handed_on : {false, true}) {
    NominalExecutor executor(a);
    WorldState world = WorldState::nominal(a, home());
    const RunResult r =
        interpreter.run(plan, executor, world, {}, 0.0, {},
                        handed_on ? std::optional(model::ToolKind::kGripper) : std::nullopt);
    ASSERT_TRUE(r.success) << r.reason;
    EXPECT_EQ(names(r).back() == "putTool", !handed_on);
    EXPECT_EQ(count(r, "putTool"), handed_on ? 1 : 2);  // the screwdriver, and the gripper?
    EXPECT_EQ(world.robot.mounted_tool.has_value(), handed_on);
  }
}

// A part put down on its storage place rests there: its belief takes the place's height and
// axis, not the tilt the wrist had when it let go (3 degrees here, 4 mm high), and keeps where
// across it was let go and how it was turned about the axis.
TEST(WorldState, APartLetGoOnItsStoragePlaceRestsFlatOnIt) {
  const Pose X_WS = pose_from_xyz_rpy(Vector3(0.45, -0.3, 0.04), Vector3(0, 0, 0.3));
  Pose X = X_WS;
  X.translation() += Vector3(0.002, -0.001, 0.004);
  X.linear() = Eigen::AngleAxisd(0.0524, Vector3::UnitX()).toRotationMatrix() *
               Eigen::AngleAxisd(0.2, Vector3::UnitZ()).toRotationMatrix() * X_WS.linear();
  const Pose R = rest_on_support(X, X_WS);
  EXPECT_NEAR(R.linear().col(2).dot(X_WS.linear().col(2)), 1.0, 1e-12);
  EXPECT_NEAR(R.translation().z(), 0.04, 1e-12);
  EXPECT_NEAR(R.translation().x(), 0.452, 1e-12);
  EXPECT_NEAR(R.translation().y(), -0.301, 1e-12);
  // The turn about the axis: 0.3 + 0.2 rad, within the tilt's small cross-coupling.
  const Vector3 x_axis = R.linear().col(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), 0.5, 2e-3);
}

// Assembly gives up on a part it still holds: it goes back to its storage place before the
// next tool is fetched, and what goes onto it (the screws through the block) stays out too.
TEST(Interpreter, APartThatCannotGoBackIsStoredAgainAndWhatGoesOntoItStaysOut) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  NominalExecutor executor(a);
  executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.kind != ApKind::kProcess || ap.name != "place") return std::nullopt;
    return scripted_failure(ApResult::Signal::kForceLimit, "contact wrench above the limit");
  });
  WorldState world = WorldState::nominal(a, home());
  for (std::size_t c = 0; c < a.components().size(); ++c) {
    if (!a.component(c).is_base()) world.objects[c].status = ObjectStatus::kStored;
    if (a.component(c).X_WS) world.objects[c].X_WC = *a.component(c).X_WS;
  }
  const RunResult r = interpreter.run(planning::inverse(valve_disassembly(a)), executor, world);
  EXPECT_FALSE(r.success);
  const std::size_t valve = *a.find_component("valve");
  EXPECT_EQ(world.objects[valve].status, ObjectStatus::kStored);
  EXPECT_FALSE(world.robot.held_object.has_value());
  EXPECT_EQ(count(r, "getTool"), 1);  // never the screwdriver with the block in hand
  for (const char* screw : {"screw_1", "screw_2"}) {
    EXPECT_EQ(world.objects[*a.find_component(screw)].status, ObjectStatus::kStored) << screw;
  }
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures.back().recovery, "left out");
}

// Issue 9: a finePos that lost its features and comes back with the component re-localized
// (the executor looked again) is not servoed again: the retry approaches the re-localized pose
// under position control only.
TEST(Interpreter, LostServoWithARelocalizedTargetFallsBackToPositionControl) {
  Bench bench("valve");
  auto& [a, interpreter, executor, world] = bench;
  const Vector3 shift(0.003, -0.002, 0.0);
  std::optional<std::size_t> servoed;
  std::vector<Pose> rough_goals;
  executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.kind == ApKind::kRoughPos) rough_goals.push_back(ap.hm.X_WG);
    if (ap.kind != ApKind::kFinePos) return std::nullopt;
    servoed = ap.hm.vsc_component;
    ApResult fail =
        scripted_failure(ApResult::Signal::kFeaturesLost, "fewer than three markers visible");
    // The component whose markers were lost (the block the screw sits in), looked at again.
    fail.X_WC_observed = translated(a.X_WC(*ap.hm.vsc_component), shift);
    return fail;
  });
  const Plan plan{PlanSense::kDisassembly,
                  {step(a, Mp::kTwist, "screw_1", model::ToolKind::kScrewdriver, 0.008, 0.0007)}};
  const RunResult r = interpreter.run(plan, executor, world);
  ASSERT_TRUE(r.success) << r.reason;
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].cause, FailureCause::kSenseAndControl);
  EXPECT_EQ(r.failures[0].recovery,
            "visual servoing lost: re-localized, fall back to position control");
  EXPECT_EQ(count(r, "finePos"), 1);  // never servoed again
  ASSERT_TRUE(servoed.has_value());
  // The retry's pre-pose moved with the re-localized block; the third roughPos is the way to
  // the storage.
  ASSERT_EQ(rough_goals.size(), 3u);
  EXPECT_NEAR((rough_goals[1].translation() - rough_goals[0].translation() - shift).norm(), 0.0,
              1e-9);
}

// Issue 9's localization fault: every pose of the survey 60 mm off. The first screw's servo
// loses its markers and the block is looked at again; so far from the survey's pose, the survey
// was off, not the block: the second screw is approached where it is, without a servo that fails
// again. A 3 mm difference is the survey's noise: it corrects the block and what sits in it, the
// parts beside it (the hose) keep their surveyed poses.
TEST(Interpreter, AComponentFoundFarFromItsSurveyedPoseCorrectsEveryPoseOfTheSurvey) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  using model::ToolKind;
  const std::size_t hose = *a.find_component("hose");
  const std::size_t screw_2 = *a.find_component("screw_2");
  // The second screw's pre-pose, the block's pose of the survey off by `error` in x (0: exact).
  const auto second_screw_goal = [&](double error, WorldState& world) {
    NominalExecutor executor(a);
    world = WorldState::nominal(a, home());
    for (skills::ObjectState& o : world.objects) {
      o.X_WC = translated(o.X_WC, Vector3(error, 0.0, 0.0));
      o.source = PoseSource::kPerceived;
    }
    int fine_seen = 0;
    std::optional<Pose> goal;
    executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
      if (ap.kind == ApKind::kRoughPos && ap.component == screw_2 && !goal) goal = ap.hm.X_WG;
      if (ap.kind != ApKind::kFinePos || fine_seen++ > 0) return std::nullopt;
      ApResult fail = scripted_failure(ApResult::Signal::kFeaturesLost, "markers out of view");
      fail.X_WC_observed = a.X_WC(*ap.hm.vsc_component);  // where the block truly is
      return fail;
    });
    const Plan plan{PlanSense::kDisassembly,
                    {step(a, Mp::kTwist, "screw_1", ToolKind::kScrewdriver, 0.008, 0.0007),
                     step(a, Mp::kTwist, "screw_2", ToolKind::kScrewdriver, 0.008, 0.0007)}};
    const RunResult r = interpreter.run(plan, executor, world);
    EXPECT_TRUE(r.success) << r.reason;
    EXPECT_EQ(count(r, "finePos"), 2);  // the second screw servos (the first fell back)
    return goal.value_or(Pose::Identity());
  };
  WorldState world;
  const Pose exact = second_screw_goal(0.0, world);
  // 60 mm: the second screw is approached where it is, and the hose is believed where it is.
  EXPECT_LT(translation_distance(second_screw_goal(0.06, world), exact), 1e-9);
  EXPECT_LT(translation_distance(world.objects[hose].X_WC, a.X_WC(hose)), 1e-9);
  // 3 mm: only the block (and the screw being worked on) changed belief.
  EXPECT_NEAR(translation_distance(second_screw_goal(0.003, world), exact), 0.003, 1e-9);
  EXPECT_NEAR(translation_distance(world.objects[hose].X_WC, a.X_WC(hose)), 0.003, 1e-9);
}

// Issue 9: the cap slips out of the fingers while they turn it. The fingers are closed on
// nothing and would come down onto the cap's top: they open (no motion) before the arm moves,
// and the re-grasp comes down open.
TEST(Interpreter, FingersAPartSlippedOutOfOpenBeforeTheArmMoves) {
  const model::Assembly a = load("cooling_lubricant");
  const Interpreter interpreter(a, home_parameters());
  NominalExecutor executor(a);
  bool slipped = false;
  executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.name != "turn" || slipped) return std::nullopt;
    slipped = true;
    return scripted_failure(ApResult::Signal::kGraspLost, "the held component slipped out");
  });
  WorldState world = WorldState::nominal(a, home());
  const Plan plan{PlanSense::kDisassembly,
                  {step(a, Mp::kTwist, "cap", model::ToolKind::kGripper, 0.006, 0.003)}};
  const RunResult r = interpreter.run(plan, executor, world);
  ASSERT_TRUE(r.success) << r.reason;
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].recovery.find("gripper opened"), std::string::npos)
      << r.failures[0].recovery;
  const std::size_t turn = r.failures[0].ap_index;
  ASSERT_LT(turn + 2, r.log.size());
  EXPECT_EQ(r.log[turn + 1].ap.name, "open");
  EXPECT_EQ(r.log[turn + 1].ap.tau.cmd, ToolCmd::kOpen);
  EXPECT_FALSE(moves(r.log[turn + 1].ap.hm.control));
  EXPECT_TRUE(moves(r.log[turn + 2].ap.hm.control));  // the way back up to re-grasp
}

// Issue 9: a bit that stalled in the screw lets go of it (a tool command, no motion) before the
// arm moves again, on every stall, the last one before the replan included.
TEST(Interpreter, StalledBitLetsGoOfTheScrewBeforeTheArmMoves) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  NominalExecutor executor(a);
  const std::size_t stuck = *a.find_component("screw_2");
  executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.name != "turn" || ap.component != stuck) return std::nullopt;
    ApResult fail = scripted_failure(ApResult::Signal::kTorqueLimit);
    fail.held_object = stuck;  // as the simulated bit: it holds the screw head it engaged
    return fail;
  });
  WorldState world = WorldState::nominal(a, home());
  const RunResult r = interpreter.run(valve_disassembly(a), executor, world);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(count(r, "disengage"), 2);
  for (std::size_t i = 0; i + 1 < r.log.size(); ++i) {
    if (r.log[i].ap.name == "turn" && r.log[i].ap.component == stuck) {
      EXPECT_EQ(r.log[i + 1].ap.name, "disengage");
      EXPECT_EQ(r.log[i + 1].ap.tau.cmd, ToolCmd::kOpen);
      EXPECT_FALSE(moves(r.log[i + 1].ap.hm.control));
    }
  }
  EXPECT_EQ(world.objects[stuck].status, ObjectStatus::kInPlace);
  EXPECT_NE(world.robot.held_object, std::optional<std::size_t>(stuck));
}

TEST(Interpreter, StuckScrewIsRetriedWithMoreTorqueThenReplannedAround) {
  // screw_2 needs more torque than the screwdriver has: one retry with 1.25× more torque
  // (2.4 → 3.0 N·m, the tool's limit); more cannot help, so it is given up and the planner is
  // asked for the rest.
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  NominalExecutor executor(a);
  const std::size_t stuck = *a.find_component("screw_2");
  std::vector<double> torques;
  executor.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.name != "turn" || ap.component != stuck) return std::nullopt;
    torques.push_back(ap.tau.value);
    return scripted_failure(ApResult::Signal::kTorqueLimit, "screw did not turn");
  });
  WorldState world = WorldState::nominal(a, home());
  std::vector<std::size_t> asked_unremovable;
  const Replanner replanner =
      [&](const WorldState& w, const std::vector<std::size_t>& unremovable) -> std::optional<Plan> {
    asked_unremovable = unremovable;
    // The rest of the task: with screw_2 in place the hose can still come out; the block cannot.
    EXPECT_EQ(w.objects[*a.find_component("screw_1")].status, ObjectStatus::kStored);
    return Plan{PlanSense::kDisassembly,
                {step(a, Mp::kPull, "hose", model::ToolKind::kGripper, 0.012)}};
  };
  const RunResult r = interpreter.run(valve_disassembly(a), executor, world, replanner);
  EXPECT_FALSE(r.success);
  EXPECT_THAT(r.reason, ::testing::HasSubstr("screw_2"));
  ASSERT_EQ(torques.size(), 2u);
  EXPECT_NEAR(torques[0], 2.4, 1e-9);  // 0.8 × 3.0 N·m
  EXPECT_NEAR(torques[1], 3.0, 1e-9);  // 2.4 × 1.25, the tool's limit
  ASSERT_EQ(r.failures.size(), 2u);
  EXPECT_THAT(r.failures[1].recovery, ::testing::HasSubstr("torque limit 3.00"));
  EXPECT_THAT(r.failures[1].recovery, ::testing::HasSubstr("replanned around 'screw_2'"));
  EXPECT_THAT(asked_unremovable, ::testing::ElementsAre(stuck));
  EXPECT_EQ(r.replans, 1);
  for (const FailureRecord& f : r.failures) EXPECT_EQ(f.cause, FailureCause::kDevice);
  // The run went on with the replanned rest: the hose was removed.
  EXPECT_EQ(world.objects[*a.find_component("hose")].status, ObjectStatus::kStored);
  EXPECT_EQ(world.objects[stuck].status, ObjectStatus::kInPlace);
  EXPECT_FALSE(world.robot.mounted_tool.has_value());
}

TEST(Interpreter, ClassifiesFailuresAsThePaperDoes) {
  SkillPrimitive ap;
  ApResult r;
  r.outcome = ApOutcome::kFailed;
  r.signal = ApResult::Signal::kNoPath;
  EXPECT_EQ(classify_failure(ap, r), FailureCause::kPlanning);
  r.signal = ApResult::Signal::kContactNotFound;  // put-down position not detected
  EXPECT_EQ(classify_failure(ap, r), FailureCause::kSenseAndControl);
  r.signal = ApResult::Signal::kGraspLost;  // component not held due to friction
  EXPECT_EQ(classify_failure(ap, r), FailureCause::kDevice);
  r.outcome = ApOutcome::kSuccess;
  EXPECT_EQ(classify_failure(ap, r), FailureCause::kNone);
}

// Returns recorded results in order, and fails the test if the interpreter asks for another
// primitive than the one recorded.
class ReplayExecutor final : public Executor {
 public:
  ReplayExecutor(const std::vector<SkillPrimitive>& aps, const std::vector<ApResult>& results)
      : aps_(aps), results_(results) {}
  ApResult execute(const SkillPrimitive& ap, const WorldState&) override {
    EXPECT_LT(next_, results_.size());
    if (next_ >= results_.size()) return {};
    EXPECT_EQ(ap.name, aps_[next_].name);
    EXPECT_TRUE(ap.hm.X_WG.matrix() == aps_[next_].hm.X_WG.matrix()) << "at primitive " << next_;
    return results_[next_++];
  }

 private:
  const std::vector<SkillPrimitive>& aps_;
  const std::vector<ApResult>& results_;
  std::size_t next_ = 0;
};

struct Observed {
  std::vector<std::size_t> started, ended;
  std::vector<WorldState> worlds;
};

ApObserver observer(Observed& o) {
  return {[&o](const ApStart& s) { o.started.push_back(s.index); },
          [&o](const ApRecord&, const WorldState& w) {
            o.ended.push_back(o.worlds.size());
            o.worlds.push_back(w);
          }};
}

bool same(const WorldState& a, const WorldState& b) {
  if (a.robot.mounted_tool != b.robot.mounted_tool || a.robot.held_object != b.robot.held_object ||
      a.robot.X_WT.matrix() != b.robot.X_WT.matrix() || a.objects.size() != b.objects.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    if (a.objects[i].status != b.objects[i].status || a.objects[i].source != b.objects[i].source ||
        a.objects[i].X_WC.matrix() != b.objects[i].X_WC.matrix()) {
      return false;
    }
  }
  return true;
}

// The observer, and the property the execution journal's resume rests on: a run is a function of
// the executor's results, so replaying recorded results decides the same skill primitives,
// failures, recoveries and replans and ends in the same world state. Checked on the hardest case
// above: a stuck screw retried with more torque, then replanned around.
TEST(InterpreterObserver, ReplayingRecordedResultsDecidesTheSameRunWithRetriesAndReplans) {
  const model::Assembly a = load("valve");
  const Interpreter interpreter(a, home_parameters());
  const std::size_t stuck = *a.find_component("screw_2");
  NominalExecutor live(a);
  live.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.name != "turn" || ap.component != stuck) return std::nullopt;
    return scripted_failure(ApResult::Signal::kTorqueLimit);
  });
  const Replanner replanner = [&](const WorldState&, const std::vector<std::size_t>&) {
    return std::optional<Plan>(Plan{
        PlanSense::kDisassembly, {step(a, Mp::kPull, "hose", model::ToolKind::kGripper, 0.012)}});
  };
  WorldState world = WorldState::nominal(a, home());
  Observed first;
  const RunResult original =
      interpreter.run(valve_disassembly(a), live, world, replanner, 0.0, observer(first));
  ASSERT_EQ(original.replans, 1);
  ASSERT_EQ(original.failures.size(), 2u);
  // One start and one end per logged primitive, in order, the end after the world update.
  ASSERT_EQ(first.started.size(), original.log.size());
  ASSERT_EQ(first.ended.size(), original.log.size());
  for (std::size_t k = 0; k < original.log.size(); ++k) EXPECT_EQ(first.started[k], k);
  EXPECT_TRUE(same(first.worlds.back(), world));

  std::vector<SkillPrimitive> aps;
  std::vector<ApResult> results;
  for (const ApRecord& rec : original.log) {
    aps.push_back(rec.ap);
    results.push_back(rec.result);
  }
  ReplayExecutor replay(aps, results);
  WorldState replayed_world = WorldState::nominal(a, home());
  Observed second;
  const RunResult replayed = interpreter.run(valve_disassembly(a), replay, replayed_world,
                                             replanner, 0.0, observer(second));
  ASSERT_EQ(replayed.log.size(), original.log.size());
  EXPECT_EQ(replayed.success, original.success);
  EXPECT_EQ(replayed.reason, original.reason);
  EXPECT_EQ(replayed.replans, original.replans);
  EXPECT_EQ(replayed.times.total(), original.times.total());
  ASSERT_EQ(replayed.failures.size(), original.failures.size());
  for (std::size_t k = 0; k < original.failures.size(); ++k) {
    EXPECT_EQ(replayed.failures[k].recovery, original.failures[k].recovery);
  }
  for (std::size_t k = 0; k < original.log.size(); ++k) {
    EXPECT_EQ(replayed.log[k].attempt, original.log[k].attempt);
    EXPECT_EQ(replayed.log[k].t_end, original.log[k].t_end);
    EXPECT_TRUE(same(second.worlds[k], first.worlds[k])) << "world after primitive " << k;
  }
  EXPECT_TRUE(same(replayed_world, world));
}

}  // namespace
}  // namespace maintbot::skills
