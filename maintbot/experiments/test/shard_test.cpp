// Shards of a campaign (issue 23): "i/N" parsed strictly, and a merge that puts the slices back
// into the campaign they were cut from, or names every trial that is missing.
#include "maintbot/experiments/shard.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "maintbot/core/error.hpp"

namespace maintbot::experiments {
namespace {

using ::testing::HasSubstr;

TEST(Shard, ParsesIOfNAndRefusesTheRestSayingWhy) {
  EXPECT_EQ(parse_shard("0/1").count, 1);
  const Shard s = parse_shard("3/4");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  for (const char* bad : {"4/4", "-1/2", "1", "a/b", "1/0", "1/2x", "/2", ""}) {
    EXPECT_THROW((void)parse_shard(bad), InputError) << bad;
  }
  try {
    (void)parse_shard("2/2");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("numbered from 0"));
  }
}

TEST(Shard, EveryJobIsInExactlyOneShard) {
  for (const int n : {1, 2, 3, 7}) {
    for (int job = 0; job < 50; ++job) {
      int holders = 0;
      for (int i = 0; i < n; ++i) holders += Shard{i, n}.holds(job) ? 1 : 0;
      EXPECT_EQ(holders, 1) << "job " << job << " of " << n << " shards";
    }
  }
}

// A campaign of `groups` × `trials` distinct trials, cut into `n` shards as run_campaign cuts
// it (job = group × trials + index, shard = job mod n).
struct Cut {
  CampaignResult whole;
  std::vector<ShardOutput> shards;
};

TrialRecord trial(std::size_t group, int index) {
  TrialRecord t;
  t.index = index;
  t.seed = 1 + 1000 * group + static_cast<std::uint64_t>(index);
  t.success = (index + static_cast<int>(group)) % 3 != 0;
  t.failure_cause = t.success ? "" : "device";
  t.times = {10.0 + index, 0.5 * static_cast<double>(group), 2.0, 1.0 / 3.0};
  t.t_exe = t.times.total();
  t.mp_count = 4;
  return t;
}

Cut cut(const std::vector<TrialGroup>& groups, int trials, int n) {
  Cut c;
  c.whole.profile = "fast";
  c.whole.seed = 1;
  c.whole.trials_per_scenario = trials;
  c.whole.ibvs.push_back({});
  c.whole.ibvs.back().final_error = 6.6e-4;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<TrialRecord> all;
    for (int k = 0; k < trials; ++k) all.push_back(trial(g, k));
    c.whole.scenarios.push_back(aggregate(groups[g].scenario, all));
    c.whole.scenarios.back().fault = groups[g].fault;
  }
  for (int i = 0; i < n; ++i) {
    CampaignResult s;
    s.profile = "fast";
    s.seed = 1;
    s.trials_per_scenario = trials;
    s.wall_time_s = 10.0 + i;
    s.machine = i == 0 ? "node a" : "node b";
    if (i == 0) s.ibvs = c.whole.ibvs;
    s.shard = ShardInfo{{i, n}, groups, "scenarios=peg_in_hole,valve"};
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<TrialRecord> mine;
      for (int k = 0; k < trials; ++k) {
        if (Shard{i, n}.holds(static_cast<int>(g) * trials + k)) mine.push_back(trial(g, k));
      }
      if (mine.empty()) continue;
      s.scenarios.push_back(aggregate(groups[g].scenario, std::move(mine)));
      s.scenarios.back().fault = groups[g].fault;
    }
    c.shards.push_back({"shard-" + std::to_string(i), std::move(s)});
  }
  return c;
}

const std::vector<TrialGroup> kGroups{
    {"peg_in_hole", "none"}, {"peg_in_hole", "grasp_slip"}, {"valve", "none"}};

TEST(Shard, MergedShardsAreTheWholeCampaignInAnyOrderOfArrival) {
  for (const int n : {1, 2, 3, 5, 11}) {  // 11 > 3 trials of a group: some shards hold none
    Cut c = cut(kGroups, 3, n);
    std::reverse(c.shards.begin(), c.shards.end());
    const CampaignResult merged = merge_shards(c.shards);
    ASSERT_EQ(merged.scenarios.size(), kGroups.size()) << n << " shards";
    EXPECT_FALSE(merged.shard.has_value());
    for (std::size_t g = 0; g < kGroups.size(); ++g) {
      const ScenarioMetrics& m = merged.scenarios[g];
      const ScenarioMetrics& w = c.whole.scenarios[g];
      EXPECT_EQ(m.name, w.name);
      EXPECT_EQ(m.fault, w.fault);
      ASSERT_EQ(m.trials.size(), 3u);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.trials[k].seed, w.trials[k].seed);
      // The same trials in the same order give the same aggregate to the bit.
      EXPECT_EQ(m.t_exe.mean, w.t_exe.mean);
      EXPECT_EQ(m.t_exe.std, w.t_exe.std);
      EXPECT_EQ(m.success_rate, w.success_rate);
      EXPECT_EQ(m.failures_device, w.failures_device);
    }
    // The figures come from shard 0; the wall time is the longest shard's.
    ASSERT_EQ(merged.ibvs.size(), 1u);
    EXPECT_EQ(merged.ibvs[0].final_error, 6.6e-4);
    EXPECT_DOUBLE_EQ(merged.wall_time_s, 10.0 + (n - 1));
  }
}

TEST(Shard, AMergeThatLacksTrialsNamesEachWithItsShard) {
  Cut c = cut(kGroups, 3, 3);
  c.shards.erase(c.shards.begin() + 1);  // shard 1/3 never came back
  try {
    (void)merge_shards(c.shards);
    FAIL() << "a merge without shard 1/3 wrote a short campaign";
  } catch (const InputError& e) {
    // Jobs 1, 4, 7 of 9: peg_in_hole#1, peg_in_hole/grasp_slip#1, valve#1.
    EXPECT_THAT(e.what(), HasSubstr("3 of 9 trials are missing"));
    EXPECT_THAT(e.what(), HasSubstr("peg_in_hole#1 (shard 1/3, not given)"));
    EXPECT_THAT(e.what(), HasSubstr("peg_in_hole/grasp_slip#1 (shard 1/3, not given)"));
    EXPECT_THAT(e.what(), HasSubstr("valve#1 (shard 1/3, not given)"));
  }
  // A shard that came back short: its report lacks one of its trials.
  c = cut(kGroups, 3, 3);
  c.shards[2].campaign.scenarios.back().trials.pop_back();
  try {
    (void)merge_shards(c.shards);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("1 of 9 trials are missing: valve#2 (shard 2/3)"));
  }
}

TEST(Shard, OutputsOfAnotherCampaignOrTwiceTheSameShardAreRefused) {
  Cut c = cut(kGroups, 3, 2);
  c.shards[1].campaign.shard->campaign = "scenarios=peg_in_hole trials=3 perception=noise_model";
  EXPECT_THROW((void)merge_shards(c.shards), InputError);
  c = cut(kGroups, 3, 2);
  c.shards[1] = c.shards[0];
  c.shards[1].origin = "copy";
  try {
    (void)merge_shards(c.shards);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shard 0/2 is given twice"));
  }
  Cut other = cut(kGroups, 3, 3);
  c = cut(kGroups, 3, 2);
  c.shards[1] = other.shards[1];
  EXPECT_THROW((void)merge_shards(c.shards), InputError);
  EXPECT_THROW((void)merge_shards({}), InputError);
}

}  // namespace
}  // namespace maintbot::experiments
