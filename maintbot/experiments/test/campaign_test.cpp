#include "maintbot/experiments/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "maintbot/execution/profile.hpp"

namespace maintbot::experiments {
namespace {

TEST(Fig7Admittance, SettlesToEachDesiredForceWithinTwoPercentInBothProfiles) {
  // The paper's Fig. 7: F_des ∈ {10, 20, 30} N along tool z against a stiff contact. Eq. (15)
  // read with u the velocity has zero steady-state force error, so the last second's mean force
  // lies within 2 % of F_des.
  for (const char* profile : {"paper", "fast"}) {
    const std::vector<AdmittanceResponse> r = admittance_experiment(profile);
    ASSERT_EQ(r.size(), 3u);
    for (const AdmittanceResponse& a : r) {
      EXPECT_NEAR(a.settled_force, a.F_des, 0.02 * a.F_des) << profile << " " << a.F_des;
      EXPECT_DOUBLE_EQ(a.force.front(), 0.0);  // starts 5 mm above the surface
      EXPECT_EQ(a.t.size(), a.force.size());
    }
  }
}

// Bounds on the final errors of the Fig. 8 experiment over seeds 1..20 (4 start poses each).
struct Fig8Bounds {
  const char* label;
  control::IbvsParams params;
  double mean;             // over all 80 runs, m
  double worst_seed_mean;  // the largest mean of one seed's 4 poses, m
  double run_bound;        // m, ...
  double fraction_below;   // ... and the fraction of the 80 runs that must end below it
};

void expect_fig8_within(const Fig8Bounds& bounds) {
  constexpr int kSeeds = 20;
  double mean = 0.0;
  double worst_seed_mean = 0.0;
  int below = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::vector<IbvsRun> runs =
        ibvs_experiment(bounds.params, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(runs.size(), 4u);
    double seed_mean = 0.0;
    for (const IbvsRun& r : runs) {
      EXPECT_NEAR(r.start_offset.norm(), 0.05, 1e-12);
      EXPECT_LT(r.error_px.back(), 0.2 * r.error_px.front()) << bounds.label << " " << seed;
      seed_mean += r.final_error / 4.0;
      below += r.final_error < bounds.run_bound ? 1 : 0;
    }
    mean += seed_mean / kSeeds;
    worst_seed_mean = std::max(worst_seed_mean, seed_mean);
  }
  EXPECT_LT(mean, bounds.mean) << bounds.label;
  EXPECT_LT(worst_seed_mean, bounds.worst_seed_mean) << bounds.label;
  EXPECT_GE(below / (4.0 * kSeeds), bounds.fraction_below) << bounds.label;
  ::testing::Test::RecordProperty(std::string(bounds.label) + "_mean_mm",
                                  std::to_string(1e3 * mean));
}

control::IbvsParams profile_ibvs(const char* profile) {
  return execution::make_profile(profile).controller.ibvs;
}

TEST(Fig8Ibvs, PaperProfileEndsBelowThePapersMeanAccuracyOnEverySeed) {
  // Paper section VI-B: start offsets of 0.05 m, k = 0.125, 20 Hz, mean accuracy 0.0012 m.
  // Measured: 0.66 mm mean, 0.94 mm worst seed mean, 73 of 80 runs below 1.2 mm.
  expect_fig8_within({"paper", profile_ibvs("paper"), 0.0012, 0.0012, 0.0012, 0.85});
}

TEST(Fig8Ibvs, FastProfileEndsWithinItsNoiseFloor) {
  // k = 1.5 servos 8/k = 5.3 s, 106 frames of 0.5 px noise at f = 300 px. From those frames no
  // estimator places the camera better than 1.20 mm mean (the Cramér–Rao bound of a lateral
  // shift against a tilt, docs/control.md); the floor of a constant gain grows with √k: measured
  // 2.46 mm mean, 4.1 mm worst seed mean, 55 of 80 runs below 3 mm.
  expect_fig8_within({"fast", profile_ibvs("fast"), 0.003, 0.005, 0.003, 0.6});
}

TEST(Fig8Ibvs, GainScheduleLowersTheFastNoiseFloor) {
  // The fast gain falling to 0.15 below about 3 px of RMS error: measured 1.62 mm mean, 2.43 mm
  // worst seed mean, 75 of 80 below 3 mm; each bound fails for the constant gain above.
  control::IbvsParams scheduled = profile_ibvs("fast");
  scheduled.gain_near = 0.15;
  scheduled.schedule_error = 0.01;
  expect_fig8_within({"fast_scheduled", scheduled, 0.002, 0.003, 0.003, 0.85});
}

}  // namespace
}  // namespace maintbot::experiments
