// Finished trials of a campaign kept beside its report (OUT/trials/), one JSON file each, written
// as each trial ends: what `maintbot run ... --resume` picks up after its process (a shard, a
// cluster job) died, so that only the unfinished trials run again (issue 23).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "maintbot/experiments/campaign.hpp"

namespace maintbot::cli {

class TrialStore {
 public:
  // The store of `out_dir` for the campaign with `signature`, cut to `shard`. A new run
  // (`resume` false) clears what an earlier run left there. A resumed one keeps it, and refuses
  // (InputError, exit 2) a folder holding another campaign's or another shard's trials.
  TrialStore(const std::filesystem::path& out_dir, const std::string& signature,
             experiments::Shard shard, bool resume);

  // The record of a trial finished earlier, checked to be that trial (index and seed); InputError
  // naming the file when it cannot be read.
  [[nodiscard]] std::optional<experiments::TrialRecord> find(
      const experiments::TrialGroup& group, const experiments::TrialOptions& trial) const;
  // Writes the record of a finished trial (to a temporary file, then renamed: a kill leaves the
  // old state or the new, never half a record).
  void save(const experiments::TrialGroup& group, const experiments::TrialRecord& record) const;

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }

 private:
  [[nodiscard]] std::filesystem::path file(const experiments::TrialGroup& group, int index) const;
  std::filesystem::path folder_;
};

}  // namespace maintbot::cli
