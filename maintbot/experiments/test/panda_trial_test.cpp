// A whole task on the 7-axis arm (issue 20): the cooling-lubricant cap (unscrew, put down, screw
// back on) with robots/panda/panda.urdf in the cell, rendered perception, the fast profile. The
// figure checked is the paper's success criterion (every component back within tolerance, the cap
// fastened), on seeds 1 and 2, where `maintbot run cooling_lubricant --robot robots/panda`
// measured S = 1.00 (t_exe 99.7 s mean).
#include <gtest/gtest.h>

#include <string>

#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"

namespace maintbot::experiments {
namespace {

TEST(PandaTrial, CoolingLubricantCapOffAndBackOnWithTheSevenAxisArm) {
  const std::string source = MAINTBOT_SOURCE_DIR;
  const model::Assembly prior =
      model::load_assembly(source + "/scenarios/cooling_lubricant/assembly.yaml");
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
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

}  // namespace
}  // namespace maintbot::experiments
