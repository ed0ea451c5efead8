// Whole tasks on the 7-axis arm (issue 20): the cooling-lubricant cap (unscrew, put down, screw
// back on) and the peg (pull, store, insert again) with robots/panda/panda.urdf in the cell,
// rendered perception, the fast profile. The figure checked is the paper's success criterion
// (every component back within tolerance, the cap fastened), on seeds 1 and 2, where
// `maintbot run <task> --trials 3 --robot robots/panda` measured S = 1.00 for both (t_exe 97.4 s
// and 49.7 s mean).
#include <gtest/gtest.h>

#include <string>

#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"

namespace maintbot::experiments {
namespace {

void expect_done_on_the_panda(const std::string& task) {
  const std::string source = MAINTBOT_SOURCE_DIR;
  const model::Assembly prior =
      model::load_assembly(source + "/scenarios/" + task + "/assembly.yaml");
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(task + " seed " + std::to_string(seed));
    TrialOptions options;
    options.seed = seed;
    options.index = static_cast<int>(seed - 1);
    options.profile = "fast";
    options.arm_mjcf = source + "/robots/panda/panda.urdf";
    options.perception = PerceptionMode::kRendered;
    const TrialRecord r = run_trial(prior, options);
    EXPECT_TRUE(r.success) << r.reason;
    for (const auto& c : r.final_state) EXPECT_TRUE(c.within_tolerance) << c.component;
    // The kinematic lower bound on the 7-axis arm: below the run, every goal reached by the IK.
    EXPECT_GT(r.lower_bound.t, 5.0);
    EXPECT_LT(r.lower_bound.t, r.t_exe);
    EXPECT_EQ(r.lower_bound.ik_misses, 0);
  }
}

TEST(PandaTrial, CoolingLubricantCapOffAndBackOnWithTheSevenAxisArm) {
  expect_done_on_the_panda("cooling_lubricant");
}

TEST(PandaTrial, PegOutAndBackInWithTheSevenAxisArm) { expect_done_on_the_panda("peg_in_hole"); }

}  // namespace
}  // namespace maintbot::experiments
