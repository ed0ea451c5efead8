// Whole tasks on arms other than the LWA4p (issue 20), rendered perception, the fast profile: on
// the 7-axis arm (robots/panda/panda.urdf) the cooling-lubricant cap (unscrew, put down, screw
// back on) and the peg (pull, store, insert again); on a user's 6-axis URDF
// (examples/robots/ur5/ur5.urdf) the peg. The figure checked is the paper's success criterion
// (every component back within tolerance, the cap fastened), on seeds 1 and 2, where
// `maintbot run <task> --trials 3 --robot <arm>` measured S = 1.00 (Panda: t_exe 93.5 s and
// 50.5 s mean; UR5 peg: 48.1 s).
#include <gtest/gtest.h>

#include <string>

#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"

namespace maintbot::experiments {
namespace {

void expect_done_on(const std::string& arm, const std::string& task) {
  const std::string source = MAINTBOT_SOURCE_DIR;
  const model::Assembly prior =
      model::load_assembly(source + "/scenarios/" + task + "/assembly.yaml");
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(arm + " " + task + " seed " + std::to_string(seed));
    TrialOptions options;
    options.seed = seed;
    options.index = static_cast<int>(seed - 1);
    options.profile = "fast";
    options.arm_mjcf = source + arm;
    options.perception = PerceptionMode::kRendered;
    const TrialRecord r = run_trial(prior, options);
    EXPECT_TRUE(r.success) << r.reason;
    for (const auto& c : r.final_state) EXPECT_TRUE(c.within_tolerance) << c.component;
    // The kinematic lower bound on the arm: below the run, every goal reached by the IK.
    EXPECT_GT(r.lower_bound.t, 5.0);
    EXPECT_LT(r.lower_bound.t, r.t_exe);
    EXPECT_EQ(r.lower_bound.ik_misses, 0);
  }
}

constexpr const char* kPanda = "/robots/panda/panda.urdf";

TEST(PandaTrial, CoolingLubricantCapOffAndBackOnWithTheSevenAxisArm) {
  expect_done_on(kPanda, "cooling_lubricant");
}

TEST(PandaTrial, PegOutAndBackInWithTheSevenAxisArm) { expect_done_on(kPanda, "peg_in_hole"); }

// The UR5's joint ranges are all centred on its stretched pose: before its home was searched off
// the table (sim::home_configuration) every transfer started in collision and this peg failed.
TEST(Ur5Trial, PegOutAndBackInWithAUsersSixAxisUrdf) {
  expect_done_on("/examples/robots/ur5/ur5.urdf", "peg_in_hole");
}

}  // namespace
}  // namespace maintbot::experiments
