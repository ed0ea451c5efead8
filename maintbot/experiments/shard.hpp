// Shards of a campaign (issue 23): the i-th of N disjoint slices of its trials, and the merge of
// the slices back into the one campaign. A trial's seed and options depend only on its place in
// the campaign (scenario, fault class, index), never on the shard that runs it, so a merged
// campaign holds the same trials as the one-process run.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "maintbot/experiments/campaign_result.hpp"

namespace maintbot::experiments {

// "i/N" with 0 <= i < N (shards are numbered from 0); throws InputError otherwise.
[[nodiscard]] Shard parse_shard(std::string_view text);

// "peg_in_hole#3" or "valve/grasp_slip#0": how a merge names a trial.
[[nodiscard]] std::string trial_name(const TrialGroup& group, int index);
// "peg_in_hole.none.3": the name of a trial's files beside its report (its record in trials/,
// its replay in replay/).
[[nodiscard]] std::string trial_file_stem(const TrialGroup& group, int index);

// A shard's campaign and where it was read from (a folder), for the merge's error messages.
struct ShardOutput {
  std::string origin;
  CampaignResult campaign;
};

// Merges shard outputs into the campaign they were cut from: every group's trials in index order,
// re-aggregated; the figures (Fig. 7, Fig. 8) from shard 0; the wall time of the longest shard;
// the machines joined. An output without shard information counts as the one shard 0/1. Throws
// InputError naming the origin when the outputs are not shards of one campaign (another count,
// options or groups, a shard given twice, a trial twice) and naming every missing trial, with
// the shard that should have run it, when trials are missing: never a short campaign.
[[nodiscard]] CampaignResult merge_shards(std::vector<ShardOutput> shards);

}  // namespace maintbot::experiments
