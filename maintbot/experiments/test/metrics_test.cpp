#include "maintbot/experiments/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace maintbot::experiments {
namespace {

TEST(Metrics, MeanAndSampleStandardDeviation) {
  // {2, 4, 4, 4, 5, 5, 7, 9}: mean 5, sample variance 32/7.
  const MeanStd v = mean_std({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(v.mean, 5.0);
  EXPECT_NEAR(v.std, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_DOUBLE_EQ(mean_std({3.0}).std, 0.0);
}

TEST(Metrics, AggregateCountsFailuresByTypeAndModeTimesAddUp) {
  std::vector<TrialRecord> trials(5);
  const char* causes[] = {"", "", "device", "sense_and_control", ""};
  for (int i = 0; i < 5; ++i) {
    trials[i].success = causes[i][0] == '\0';
    trials[i].failure_cause = causes[i];
    trials[i].times = {100.0 + i, 10.0, 50.0, 20.0};
    trials[i].t_exe = trials[i].times.total();
  }
  const ScenarioMetrics m = aggregate("panel", trials);
  EXPECT_DOUBLE_EQ(m.success_rate, 0.6);
  EXPECT_EQ(m.failures_device, 1);
  EXPECT_EQ(m.failures_sense_and_control, 1);
  EXPECT_EQ(m.failures_planning, 0);
  EXPECT_NEAR(m.t_path.mean + m.t_vsc.mean + m.t_ftc.mean + m.t_n.mean, m.t_exe.mean, 1e-9);
}

TEST(Metrics, PaperTableIIValues) {
  const PaperRow* valve = paper_row("valve");
  ASSERT_NE(valve, nullptr);
  EXPECT_DOUBLE_EQ(valve->t_exe, 544.385);
  EXPECT_EQ(valve->mp_count, 12);
  // The paper's columns add up: t_path + t_vsc + t_ftc + t_n = t_exe within its rounding.
  for (const PaperRow& row : kPaperTableII) {
    EXPECT_NEAR(row.t_path + row.t_vsc + row.t_ftc + row.t_n, row.t_exe, 0.01) << row.scenario;
  }
  EXPECT_EQ(paper_row("nothing"), nullptr);
}

}  // namespace
}  // namespace maintbot::experiments
