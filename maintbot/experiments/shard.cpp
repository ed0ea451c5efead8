#include "maintbot/experiments/shard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <optional>
#include <set>

#include "maintbot/core/error.hpp"

namespace maintbot::experiments {
namespace {

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

// A shard output's own information, or that of the one shard 0/1 for a whole campaign's.
ShardInfo shard_info_of(const CampaignResult& c) {
  if (c.shard) return *c.shard;
  ShardInfo info;
  for (const ScenarioMetrics& m : c.scenarios) info.groups.push_back({m.name, m.fault});
  return info;
}

// Lists at most this many missing trials by name; the rest are counted.
constexpr std::size_t kListedMissing = 24;

}  // namespace

Shard parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  const auto bad = [&](const std::string& why) {
    return InputError({}, fmt::format("--shard '{}': {}", text, why));
  };
  if (slash == std::string_view::npos) throw bad("expected i/N, e.g. 0/4");
  const std::optional<int> index = parse_int(text.substr(0, slash));
  const std::optional<int> count = parse_int(text.substr(slash + 1));
  if (!index || !count) throw bad("expected i/N with whole numbers, e.g. 0/4");
  if (*count < 1) throw bad("the number of shards N must be at least 1");
  if (*index < 0 || *index >= *count) {
    throw bad(fmt::format("shards are numbered from 0: i must be in 0..{}", *count - 1));
  }
  return {*index, *count};
}

std::string trial_name(const TrialGroup& group, int index) {
  return group.fault == "none" ? fmt::format("{}#{}", group.scenario, index)
                               : fmt::format("{}/{}#{}", group.scenario, group.fault, index);
}

std::string trial_file_stem(const TrialGroup& group, int index) {
  return fmt::format("{}.{}.{}", group.scenario, group.fault, index);
}

CampaignResult merge_shards(std::vector<ShardOutput> shards) {
  if (shards.empty()) throw InputError({}, "merge: no shard outputs given");
  const ShardInfo first = shard_info_of(shards.front().campaign);
  const CampaignResult& head = shards.front().campaign;
  std::map<int, std::string> origin_of_index;
  for (const ShardOutput& s : shards) {
    const ShardInfo info = shard_info_of(s.campaign);
    const auto refuse = [&](const std::string& why) {
      return InputError(
          {s.origin, 0, 0},
          fmt::format("not a shard of the same campaign as '{}': {}", shards.front().origin, why));
    };
    if (info.shard.count != first.shard.count) {
      throw refuse(fmt::format("it is shard {}/{}, the first is of {} shards", info.shard.index,
                               info.shard.count, first.shard.count));
    }
    if (info.campaign != first.campaign) {
      throw refuse(
          fmt::format("its options are '{}', the first's '{}'", info.campaign, first.campaign));
    }
    if (info.groups != first.groups) throw refuse("it has other scenarios or fault classes");
    if (s.campaign.profile != head.profile || s.campaign.seed != head.seed ||
        s.campaign.trials_per_scenario != head.trials_per_scenario) {
      throw refuse("another profile, seed or number of trials");
    }
    const auto [it, inserted] = origin_of_index.emplace(info.shard.index, s.origin);
    if (!inserted) {
      throw InputError({s.origin, 0, 0},
                       fmt::format("shard {}/{} is given twice (also in '{}')", info.shard.index,
                                   info.shard.count, it->second));
    }
  }
  const int trials = head.trials_per_scenario;
  if (trials < 1) {
    throw InputError({shards.front().origin, 0, 0},
                     fmt::format("{} trials per scenario: not a campaign", trials));
  }
  // Every group's trials by index, from whichever shard ran them.
  std::vector<std::vector<std::optional<TrialRecord>>> found(
      first.groups.size(),
      std::vector<std::optional<TrialRecord>>(static_cast<std::size_t>(trials)));
  std::set<std::string> machines;
  CampaignResult merged;
  merged.profile = head.profile;
  merged.seed = head.seed;
  merged.trials_per_scenario = trials;
  for (ShardOutput& s : shards) {
    machines.insert(s.campaign.machine);
    merged.wall_time_s = std::max(merged.wall_time_s, s.campaign.wall_time_s);
    if ((s.campaign.shard ? s.campaign.shard->shard.index : 0) == 0) {  // shard 0 has the figures
      merged.admittance = std::move(s.campaign.admittance);
      merged.ibvs = std::move(s.campaign.ibvs);
    }
    for (ScenarioMetrics& m : s.campaign.scenarios) {
      const auto g =
          std::find(first.groups.begin(), first.groups.end(), TrialGroup{m.name, m.fault});
      if (g == first.groups.end()) {
        throw InputError({s.origin, 0, 0},
                         fmt::format("trials of '{}' under '{}', which is not among the "
                                     "campaign's groups",
                                     m.name, m.fault));
      }
      auto& slots = found[static_cast<std::size_t>(g - first.groups.begin())];
      for (TrialRecord& t : m.trials) {
        if (t.index < 0 || t.index >= trials) {
          throw InputError({s.origin, 0, 0},
                           fmt::format("trial {} has index {}, outside 0..{}",
                                       trial_name(*g, t.index), t.index, trials - 1));
        }
        auto& slot = slots[static_cast<std::size_t>(t.index)];
        if (slot) {
          throw InputError({s.origin, 0, 0},
                           fmt::format("trial {} is there twice", trial_name(*g, t.index)));
        }
        slot = std::move(t);
      }
    }
  }
  std::vector<std::string> missing;
  std::size_t missing_count = 0;
  for (std::size_t g = 0; g < first.groups.size(); ++g) {
    for (int k = 0; k < trials; ++k) {
      if (found[g][static_cast<std::size_t>(k)]) continue;
      ++missing_count;
      if (missing.size() >= kListedMissing) continue;
      const int job = static_cast<int>(g) * trials + k;
      const int shard = job % first.shard.count;
      missing.push_back(fmt::format("{} (shard {}/{}{})", trial_name(first.groups[g], k), shard,
                                    first.shard.count,
                                    origin_of_index.count(shard) ? "" : ", not given"));
    }
  }
  if (missing_count > 0) {
    std::string list = fmt::format("{}", fmt::join(missing, ", "));
    if (missing_count > missing.size()) {
      list += fmt::format(" and {} more", missing_count - missing.size());
    }
    throw InputError({}, fmt::format("merge: {} of {} trials are missing: {}", missing_count,
                                     first.groups.size() * static_cast<std::size_t>(trials), list));
  }
  for (std::size_t g = 0; g < first.groups.size(); ++g) {
    std::vector<TrialRecord> records;
    for (auto& slot : found[g]) records.push_back(std::move(*slot));
    merged.scenarios.push_back(aggregate(first.groups[g].scenario, std::move(records)));
    merged.scenarios.back().fault = first.groups[g].fault;
  }
  merged.machine = fmt::format("{}", fmt::join(machines, "; "));
  return merged;
}

}  // namespace maintbot::experiments
