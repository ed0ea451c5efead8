// The interpreter's observer and the property the execution journal's resume rests on: a run is
// a function of the executor's results, so replaying recorded results decides the same skill
// primitives, failures, recoveries and replans and ends in the same world state. Checked on the
// hardest case the interpreter has: a stuck screw retried with more torque, then replanned
// around.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "maintbot/model/loader.hpp"
#include "maintbot/skills/dry_run.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::skills {
namespace {

using planning::Mp;
using planning::Plan;
using planning::PlanSense;
using planning::PlanStep;

model::Assembly load_valve() {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/valve/assembly.yaml");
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

Plan disassembly(const model::Assembly& a) {
  using model::ToolKind;
  return {PlanSense::kDisassembly,
          {step(a, Mp::kTwist, "screw_1", ToolKind::kScrewdriver, 0.008, 0.0007),
           step(a, Mp::kTwist, "screw_2", ToolKind::kScrewdriver, 0.008, 0.0007),
           step(a, Mp::kPull, "hose", ToolKind::kGripper, 0.012)}};
}

SkillParameters parameters() {
  SkillParameters p;
  p.X_WT_home = pose_from_xyz_rpy(Vector3(0.3, 0.0, 0.4), Vector3(3.14159265, 0, 0));
  return p;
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
    EXPECT_TRUE(ap.hm.X_WG.isApprox(aps_[next_].hm.X_WG, 0.0)) << "at primitive " << next_;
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
      !a.robot.X_WT.isApprox(b.robot.X_WT, 0.0) || a.objects.size() != b.objects.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    if (a.objects[i].status != b.objects[i].status || a.objects[i].source != b.objects[i].source ||
        !a.objects[i].X_WC.isApprox(b.objects[i].X_WC, 0.0)) {
      return false;
    }
  }
  return true;
}

TEST(InterpreterObserver, ReplayingRecordedResultsDecidesTheSameRunWithRetriesAndReplans) {
  const model::Assembly a = load_valve();
  const Interpreter interpreter(a, parameters());
  const std::size_t stuck = *a.find_component("screw_2");
  NominalExecutor live(a);
  live.set_script([&](std::size_t, const SkillPrimitive& ap) -> std::optional<ApResult> {
    if (ap.name != "turn" || ap.component != stuck) return std::nullopt;
    ApResult fail;
    fail.outcome = ApOutcome::kFailed;
    fail.signal = ApResult::Signal::kTorqueLimit;
    return fail;
  });
  const Replanner replanner = [&](const WorldState&, const std::vector<std::size_t>&) {
    return std::optional<Plan>(Plan{
        PlanSense::kDisassembly, {step(a, Mp::kPull, "hose", model::ToolKind::kGripper, 0.012)}});
  };
  WorldState world = WorldState::nominal(a, parameters().X_WT_home);
  Observed first;
  const RunResult original =
      interpreter.run(disassembly(a), live, world, replanner, 0.0, observer(first));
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
  WorldState replayed_world = WorldState::nominal(a, parameters().X_WT_home);
  Observed second;
  const RunResult replayed =
      interpreter.run(disassembly(a), replay, replayed_world, replanner, 0.0, observer(second));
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
