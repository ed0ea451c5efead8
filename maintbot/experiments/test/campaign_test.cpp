#include "maintbot/experiments/campaign.hpp"

#include <gtest/gtest.h>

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

TEST(Fig8Ibvs, FourStartPosesConvergeBelowThePapersMeanAccuracy) {
  // Paper section VI-B: start offsets of 0.05 m, k = 0.125, 20 Hz, mean accuracy 0.0012 m.
  const std::vector<IbvsRun> runs = ibvs_experiment("paper", 3);
  ASSERT_EQ(runs.size(), 4u);
  double mean = 0.0;
  for (const IbvsRun& r : runs) {
    EXPECT_NEAR(r.start_offset.norm(), 0.05, 1e-12);
    EXPECT_LT(r.final_error, 0.0012) << "pose " << r.pose;
    EXPECT_LT(r.error_px.back(), 0.2 * r.error_px.front());
    mean += r.final_error / 4.0;
  }
  EXPECT_LT(mean, 0.0012);
}

}  // namespace
}  // namespace maintbot::experiments
