#include "maintbot/cli/trial_store.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "maintbot/core/error.hpp"
#include "maintbot/core/files.hpp"
#include "maintbot/experiments/record_json.hpp"
#include "maintbot/experiments/shard.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader = "maintbot trial records";

std::string campaign_text(const std::string& signature, experiments::Shard shard) {
  return fmt::format("{}\n{}\nshard {}/{}\n", kHeader, signature, shard.index, shard.count);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TrialStore::TrialStore(const fs::path& out_dir, const std::string& signature,
                       experiments::Shard shard, bool resume)
    : folder_(out_dir / "trials") {
  const fs::path campaign = folder_ / "campaign.txt";
  const std::string expected = campaign_text(signature, shard);
  std::error_code ec;
  if (resume && fs::exists(campaign)) {
    const std::string found = read_text(campaign);
    if (found != expected) {
      throw InputError(
          {campaign.string(), 0, 0},
          fmt::format("--resume: this folder holds the trials of another campaign or shard "
                      "(it says '{}', this run is '{}'); give another --out or run without "
                      "--resume",
                      found.substr(found.find('\n') + 1),
                      expected.substr(expected.find('\n') + 1)));
    }
    return;
  }
  if (fs::exists(folder_)) {
    // What an earlier run left: its records and their campaign file, nothing else.
    for (const fs::directory_entry& e : fs::directory_iterator(folder_, ec)) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() == ".json" || e.path().extension() == ".tmp" ||
          name == "campaign.txt") {
        fs::remove(e.path(), ec);
      }
    }
  }
  fs::create_directories(folder_, ec);
  if (ec) {
    throw InputError({folder_.string(), 0, 0},
                     "cannot create the trial records' folder: " + ec.message());
  }
  write_file_atomically(campaign, expected, "the trial records' campaign");
}

fs::path TrialStore::file(const experiments::TrialGroup& group, int index) const {
  return folder_ / (experiments::trial_file_stem(group, index) + ".json");
}

std::optional<experiments::TrialRecord> TrialStore::find(
    const experiments::TrialGroup& group, const experiments::TrialOptions& trial) const {
  const fs::path path = file(group, trial.index);
  if (!fs::exists(path)) return std::nullopt;
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError({path.string(), 0, 0}, fmt::format("is not a trial record: {}", e.what()));
  }
  experiments::TrialRecord record = experiments::trial_from_json(document, path.string());
  if (record.index != trial.index || record.seed != trial.seed) {
    throw InputError({path.string(), 0, 0},
                     fmt::format("holds trial {} with seed {}, where trial {} with seed {} was "
                                 "expected",
                                 record.index, record.seed, trial.index, trial.seed));
  }
  return record;
}

void TrialStore::save(const experiments::TrialGroup& group,
                      const experiments::TrialRecord& record) const {
  write_file_atomically(file(group, record.index), experiments::trial_to_json(record).dump() + "\n",
                        "a trial record");
}

}  // namespace maintbot::cli
