#include "maintbot/experiments/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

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

// Final errors of the Fig. 8 experiment over seeds 1..20 (4 start poses each).
struct Fig8Figures {
  double mean = 0.0;            // over all 80 runs, m
  double worst_seed_mean = 0.0;  // the largest mean of one seed's 4 poses, m
  double fraction_below = 0.0;  // of the 80 runs, below `bound`
};

Fig8Figures fig8_over_seeds(const char* profile, double bound) {
  constexpr int kSeeds = 20;
  Fig8Figures f;
  int below = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::vector<IbvsRun> runs = ibvs_experiment(profile, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(runs.size(), 4u);
    double seed_mean = 0.0;
    for (const IbvsRun& r : runs) {
      EXPECT_NEAR(r.start_offset.norm(), 0.05, 1e-12);
      EXPECT_LT(r.error_px.back(), 0.2 * r.error_px.front()) << profile << " seed " << seed;
      seed_mean += r.final_error / 4.0;
      below += r.final_error < bound ? 1 : 0;
    }
    f.mean += seed_mean / kSeeds;
    f.worst_seed_mean = std::max(f.worst_seed_mean, seed_mean);
  }
  f.fraction_below = below / (4.0 * kSeeds);
  return f;
}

TEST(Fig8Ibvs, PaperProfileEndsBelowThePapersMeanAccuracyOnEverySeed) {
  // Paper section VI-B: start offsets of 0.05 m, k = 0.125, 20 Hz, mean accuracy 0.0012 m.
  // Measured: 0.66 mm mean, 0.94 mm worst seed mean, 73 of 80 runs below 1.2 mm.
  const Fig8Figures f = fig8_over_seeds("paper", 0.0012);
  EXPECT_LT(f.mean, 0.0012);
  EXPECT_LT(f.worst_seed_mean, 0.0012);
  EXPECT_GE(f.fraction_below, 0.85);
  RecordProperty("paper_mean_mm", std::to_string(1e3 * f.mean));
}

TEST(Fig8Ibvs, FastProfileGainScheduleLowersTheNoiseFloor) {
  // The fast profile servos 8/k = 5.3 s, 106 frames of 0.5 px noise at f = 300 px. From those
  // frames no estimator places the camera better than 1.20 mm mean (the Cramér–Rao bound of a
  // lateral shift against a tilt, docs/control.md). The constant k = 1.5 ended at 2.46 mm mean,
  // 4.1 mm worst seed mean, 55 of 80 runs below 3 mm; the schedule measured 1.62 mm, 2.43 mm and
  // 75 of 80, so each bound below fails for the constant gain.
  const Fig8Figures f = fig8_over_seeds("fast", 0.003);
  EXPECT_LT(f.mean, 0.002);
  EXPECT_LT(f.worst_seed_mean, 0.003);
  EXPECT_GE(f.fraction_below, 0.85);
  RecordProperty("fast_mean_mm", std::to_string(1e3 * f.mean));
}

}  // namespace
}  // namespace maintbot::experiments
