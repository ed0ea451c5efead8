// `maintbot run --shard i/N`, `maintbot merge` and `--resume` (issue 23), on real trials of the
// peg in hole (noise-model perception and straight transfers keep them short). The invariant is
// exact: a trial's seed depends only on its place in the campaign, the simulation is
// deterministic, so the merged shards' report equals the one-process run's in every field but
// the wall-clock measurements (report::without_wall_times).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/test/cli_test_support.hpp"
#include "maintbot/report/read.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

json read_json(const fs::path& file) { return json::parse(test::read_text(file)); }

std::vector<std::string> campaign_args(const fs::path& out) {
  return {"run",          "peg_in_hole", "--trials",       "2",        "--seed", "1",
          "--perception", "noise_model", "--path-planner", "straight", "--out",  out.string()};
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// The one-process run and its two shards, run once for the suite.
class ShardCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test of the suite in a process of its own, two
    // at a time.
    root_ = fs::temp_directory_path() / ("maintbot_shard_cli_test." + std::to_string(::getpid()));
    fs::remove_all(root_);
    whole_ = test::run(with(campaign_args(root_ / "whole"), {"--progress", "json"}));
    shard_[0] = test::run(with(campaign_args(root_ / "shard-0"), {"--shard", "0/2"}));
    shard_[1] = test::run(
        with(campaign_args(root_ / "shard-1"), {"--shard", "1/2", "--progress", "lines"}));
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path root_;
  static test::Result whole_;
  static test::Result shard_[2];
};
fs::path ShardCli::root_;
test::Result ShardCli::whole_;
test::Result ShardCli::shard_[2];

TEST_F(ShardCli, TwoShardsMergedEqualTheOneProcessRun) {
  ASSERT_LE(whole_.code, kTaskFailed) << whole_.err;
  ASSERT_LE(shard_[0].code, kTaskFailed) << shard_[0].err;
  ASSERT_LE(shard_[1].code, kTaskFailed) << shard_[1].err;
  // Each shard holds its own trial (jobs 0 and 1 of 2) and says which slice it is.
  const json s0 = read_json(root_ / "shard-0" / "report.json");
  const json s1 = read_json(root_ / "shard-1" / "report.json");
  EXPECT_EQ(s0["shard"]["index"], 0);
  EXPECT_EQ(s1["shard"]["count"], 2);
  ASSERT_EQ(s0["scenarios"]["peg_in_hole"]["trials"].size(), 1u);
  EXPECT_EQ(s0["scenarios"]["peg_in_hole"]["trials"][0]["index"], 0);
  EXPECT_EQ(s1["scenarios"]["peg_in_hole"]["trials"][0]["index"], 1);
  // The campaign-level figures are measured by shard 0 alone.
  EXPECT_EQ(s0["figures"]["ibvs"].size(), 4u);
  EXPECT_TRUE(s1["figures"]["ibvs"].empty());

  const test::Result merged =
      test::run({"merge", (root_ / "shard-1").string(), (root_ / "shard-0").string(), "--out",
                 (root_ / "merged").string(), "--json"});
  EXPECT_EQ(merged.code, whole_.code) << merged.err;
  // --json: stdout is the one merged document, the same as the file written.
  const json printed = json::parse(merged.out);
  const json whole = read_json(root_ / "whole" / "report.json");
  const json file = read_json(root_ / "merged" / "report.json");
  EXPECT_EQ(printed, file);
  const json a = report::without_wall_times(file);
  const json b = report::without_wall_times(whole);
  EXPECT_EQ(a, b) << json::diff(b, a).dump(1);
  EXPECT_FALSE(file.contains("shard"));
  EXPECT_TRUE(fs::exists(root_ / "merged" / "report.html"));
  // The trials themselves are there, with their seeds (campaign seed 1 + index).
  ASSERT_EQ(file["scenarios"]["peg_in_hole"]["trials"].size(), 2u);
  EXPECT_EQ(file["scenarios"]["peg_in_hole"]["trials"][1]["seed"], 2);
}

TEST_F(ShardCli, ProgressIsOneJsonObjectOrOneLinePerTrialOnStderr) {
  std::vector<json> lines;
  std::istringstream err(whole_.err);
  for (std::string line; std::getline(err, line);) {
    if (!line.empty() && line.front() == '{') lines.push_back(json::parse(line));
  }
  ASSERT_EQ(lines.size(), 2u) << whole_.err;
  EXPECT_EQ(lines.back()["done"], 2);
  EXPECT_EQ(lines.back()["total"], 2);
  EXPECT_EQ(lines.back()["scenario"], "peg_in_hole");
  EXPECT_EQ(lines.back()["eta_s"], 0.0);  // nothing left
  for (const json& l : lines) {
    EXPECT_GT(l["wall_time_s"].get<double>(), 0.0);
    EXPECT_GE(l["success_rate"].get<double>(), 0.0);
  }
  // Without a terminal or a mode: one line per trial, naming it and its seed.
  EXPECT_THAT(shard_[1].err, HasSubstr("trial 1/1: peg_in_hole#1 (seed 2)"));
  EXPECT_THAT(shard_[0].err, HasSubstr("trial 1/1: peg_in_hole#0 (seed 1)"));
}

TEST_F(ShardCli, AMergeThatLacksAShardNamesTheMissingTrialsAndExitsTwo) {
  const test::Result merged =
      test::run({"merge", (root_ / "shard-0").string(), "--out", (root_ / "short").string()});
  EXPECT_EQ(merged.code, kBadInput);
  EXPECT_THAT(merged.err,
              HasSubstr("1 of 2 trials are missing: peg_in_hole#1 (shard 1/2, not given)"));
  EXPECT_FALSE(fs::exists(root_ / "short" / "report.json"));
  // A folder that holds no report.
  const test::Result none =
      test::run({"merge", (root_ / "nowhere").string(), "--out", (root_ / "short").string()});
  EXPECT_EQ(none.code, kBadInput);
  EXPECT_THAT(none.err, HasSubstr((root_ / "nowhere" / "report.json").string()));
}

TEST_F(ShardCli, AResumedRunKeepsItsFinishedTrialsAndRunsOnlyTheRest) {
  // A copy of the one-process run's output as a killed run would have left it: trial 0 finished
  // (its record marked, to tell a kept record from a re-run), trial 1 not.
  const fs::path dir = root_ / "resumed";
  fs::remove_all(dir);
  fs::copy(root_ / "whole", dir, fs::copy_options::recursive);
  fs::remove(dir / "report.json");
  const fs::path kept = dir / "trials" / "peg_in_hole.none.0.json";
  ASSERT_TRUE(fs::exists(kept));
  json record = read_json(kept);
  record["t_exe"] = 12345.0;
  std::ofstream(kept) << record.dump();
  fs::remove(dir / "trials" / "peg_in_hole.none.1.json");

  const test::Result resumed = test::run(with(campaign_args(dir), {"--resume"}));
  ASSERT_LE(resumed.code, kTaskFailed) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("(from the earlier run)"));
  const json report = read_json(dir / "report.json");
  const json whole = read_json(root_ / "whole" / "report.json");
  const json& trials = report["scenarios"]["peg_in_hole"]["trials"];
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[0]["t_exe"], 12345.0);  // kept, not run again
  EXPECT_EQ(report::without_wall_times(trials[1]),
            report::without_wall_times(whole["scenarios"]["peg_in_hole"]["trials"][1]));
  // The re-run trial's record is kept too, for the next resume.
  EXPECT_TRUE(fs::exists(dir / "trials" / "peg_in_hole.none.1.json"));
}

TEST_F(ShardCli, ResumeRefusesTheTrialsOfAnotherCampaign) {
  const fs::path dir = root_ / "other";
  fs::remove_all(dir);
  fs::copy(root_ / "shard-0", dir, fs::copy_options::recursive);
  // Shard 0/2's trials, resumed as the whole campaign: another slice.
  const test::Result r = test::run(with(campaign_args(dir), {"--resume"}));
  EXPECT_EQ(r.code, kBadInput);
  EXPECT_THAT(r.err, HasSubstr((dir / "trials" / "campaign.txt").string()));
  EXPECT_THAT(r.err, HasSubstr("another campaign or shard"));
}

TEST(ShardCliInput, ABadShardIsBadInputSayingWhy) {
  const test::Result r = test::run({"run", "peg_in_hole", "--shard", "2/2"});
  EXPECT_EQ(r.code, kBadInput);
  EXPECT_THAT(r.err, HasSubstr("--shard '2/2'"));
  EXPECT_THAT(r.err, HasSubstr("numbered from 0"));
  EXPECT_EQ(test::run({"run", "peg_in_hole", "--shard", "one/two"}).code, kBadInput);
  EXPECT_EQ(test::run({"run", "peg_in_hole", "--progress", "fireworks"}).code, kBadInput);
  EXPECT_EQ(test::run({"merge", "--out", "x"}).code, kBadInput);  // no shard folders
}

}  // namespace
}  // namespace maintbot::cli
