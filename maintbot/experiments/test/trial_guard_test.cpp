// The trial guard (issue 17 item 8): a run without progress ends, on simulated time, as a device
// failure with its reason; one that makes progress is never stopped by it.
#include "maintbot/experiments/trial_guard.hpp"

#include <gtest/gtest.h>

#include <string>

#include "maintbot/experiments/remote_trial.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::experiments {
namespace {

model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

// Standing still with no progress reported, the guard throws in the first step past its 0.5 s;
// reporting progress every 0.2 s it never does over 3 s.
TEST(TrialGuard, ThrowsOnTheFirstStepPastTheLimitWithoutProgress) {
  sim::SimulatedRobot cell(sim::build_cell(scenario("peg_in_hole"), sim::default_arm_mjcf_path()));
  TrialGuardLimits limits;
  limits.no_progress_s = 0.5;
  {
    TrialGuardRobot guarded(cell, limits);
    const double t0 = guarded.time_s();
    double thrown_at = -1.0;
    try {
      for (int i = 0; i < 2000; ++i) guarded.step();
    } catch (const TrialGuardError& e) {
      thrown_at = guarded.time_s() - t0;
      EXPECT_NE(std::string(e.what()).find("no progress"), std::string::npos) << e.what();
    }
    EXPECT_GT(thrown_at, 0.5);
    EXPECT_LE(thrown_at, 0.5 + guarded.control_period_s() + 1e-9);
  }
  TrialGuardRobot guarded(cell, limits);
  EXPECT_NO_THROW({
    for (int i = 0; i < 3000; ++i) {
      if (i % 200 == 0) guarded.progressed();
      guarded.step();
    }
  });
}

// A peg trial (noise-model perception) whose guard allows 2 s without progress.
TrialOptions stuck_options(std::uint64_t seed) {
  TrialOptions options;
  options.seed = seed;
  options.arm_mjcf = sim::default_arm_mjcf_path();
  options.perception = PerceptionMode::kNoiseModel;
  options.guard.no_progress_s = 2.0;
  return options;
}

// A trial whose guard allows 2 s without a primitive starting or ending (the first transfer
// takes longer) ends as a device failure of the run stage, naming the guard, in the simulated
// time of that transfer (seeds 1 and 2).
TEST(TrialGuard, AStuckTrialEndsAsADeviceFailure) {
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    const TrialRecord r = run_trial(scenario("peg_in_hole"), stuck_options(seed));
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.failure_cause, "device");
    EXPECT_EQ(r.reason.rfind("run: no progress", 0), 0u) << r.reason;
  }
}

// The same over the two halves of a remote trial (issue 24), the cell's half in this process: the
// guard stands in front of the robot the controller's half drives, and the cell still scores.
TEST(TrialGuard, AStuckRemoteTrialEndsAsADeviceFailure) {
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    const TrialOptions options = stuck_options(seed);
    const model::Assembly prior = scenario("peg_in_hole");
    CellTrial cell(prior, options);
    const RemoteCell remote{cell.robot(), cell.tool_offsets(), [&cell] { return cell.score(); }};
    const TrialRecord r = run_remote_trial(prior, options, remote);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.failure_cause, "device");
    EXPECT_EQ(r.reason.rfind("run: no progress", 0), 0u) << r.reason;
    EXPECT_FALSE(r.final_state.empty());  // the cell scored where the run left the parts
    EXPECT_LT(cell.robot().time_s(), 30.0);  // stopped in the first transfer, not at its end
  }
}

}  // namespace
}  // namespace maintbot::experiments
