// Issue 23, for real: a single-node Slurm cluster on localhost (scripts/slurm/local-cluster)
// runs a 2-shard campaign through scripts/slurm/submit-campaign, that is the unmodified
// campaign.sbatch as a job array and merge.sbatch depending on it; the merged report must equal
// the one-process run's in every field but the wall-clock ones, and the shards' outputs carry
// their Slurm job. The cluster is started and stopped by the test; ctest runs it alone
// (RESOURCE_LOCK slurm).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/test/cli_test_support.hpp"
#include "maintbot/report/read.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kScripts = fs::path(MAINTBOT_SOURCE_DIR) / "scripts" / "slurm";

using test::on_path;

// Runs a shell command; its exit code, and what it printed on stdout in `out`.
int shell(const std::string& command, std::string* out = nullptr) {
  const fs::path capture = fs::temp_directory_path() / "maintbot_slurm_test_stdout.txt";
  const int status = std::system((command + " > " + capture.string()).c_str());
  if (out != nullptr) {
    std::ifstream in(capture);
    std::ostringstream text;
    text << in.rdbuf();
    *out = text.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using test::read_text;

// The cluster for one test, stopped whatever happens.
class LocalCluster {
 public:
  explicit LocalCluster(fs::path state) : state_(std::move(state)) {
    started_ = shell((kScripts / "local-cluster").string() + " start " + state_.string()) == 0;
  }
  ~LocalCluster() {
    (void)shell((kScripts / "local-cluster").string() + " stop " + state_.string());
  }
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] std::string env() const {
    return "SLURM_CONF=" + (state_ / "slurm.conf").string() + " ";
  }
  [[nodiscard]] std::string logs() const {
    return read_text(state_ / "slurmctld.log") + read_text(state_ / "slurmd.log");
  }

 private:
  fs::path state_;
  bool started_ = false;
};

TEST(SlurmCampaign, ATwoShardJobArrayMergedEqualsTheOneProcessRun) {
  if (!on_path("sbatch") || !on_path("munged") || !on_path("slurmctld")) {
    GTEST_SKIP() << "Slurm is not installed (scripts/install-deps installs slurm-wlm and munge)";
  }
  const fs::path root = fs::temp_directory_path() / "maintbot_slurm_campaign_test";
  fs::remove_all(root);
  fs::create_directories(root);
  const LocalCluster cluster(root / "cluster");
  ASSERT_TRUE(cluster.started()) << cluster.logs();
  const std::string args =
      "peg_in_hole --trials 2 --seed 1 --perception noise_model --path-planner straight";
  std::string ids;
  ASSERT_EQ(shell(cluster.env() + "MAINTBOT=" + std::string(MAINTBOT_EXE) + " " +
                      (kScripts / "submit-campaign").string() + " 2 " + (root / "out").string() +
                      " " + args,
                  &ids),
            0)
      << cluster.logs();
  std::istringstream in(ids);
  std::string array_job, merge_job;
  in >> array_job >> merge_job;
  ASSERT_FALSE(merge_job.empty()) << ids;

  // The one-process run, in this process, while the cluster works.
  const fs::path whole = root / "whole";
  const test::Result one = test::run({"run", "peg_in_hole", "--trials", "2", "--seed", "1",
                                      "--perception", "noise_model", "--path-planner", "straight",
                                      "--out", whole.string(), "--progress", "none"});
  ASSERT_LE(one.code, kTaskFailed) << one.err;

  // The merge job leaves the queue once it has run (a few seconds after the array).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  std::string queued = "?";
  while (std::chrono::steady_clock::now() < deadline) {
    ASSERT_EQ(
        shell(cluster.env() + "squeue -h -j " + merge_job + "," + array_job + " -o %i 2>/dev/null",
              &queued),
        0);
    if (queued.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  ASSERT_TRUE(queued.empty()) << "still queued after 5 min: " << queued << cluster.logs();
  const fs::path merged = root / "out" / "merged" / "report.json";
  ASSERT_TRUE(fs::exists(merged)) << read_text(root / "out" / ("slurm-merge-" + merge_job + ".out"))
                                  << read_text(root / "out" / ("slurm-" + array_job + "_0.out"));
  const json a = json::parse(read_text(merged));
  const json b = json::parse(read_text(whole / "report.json"));
  EXPECT_EQ(report::without_wall_times(a), report::without_wall_times(b))
      << json::diff(report::without_wall_times(b), report::without_wall_times(a)).dump(1);
  // Each shard ran as its own Slurm job and says so, in its report and beside it.
  for (const char* shard : {"shard-0", "shard-1"}) {
    const json s = json::parse(read_text(root / "out" / shard / "report.json"));
    EXPECT_THAT(s["machine"].get<std::string>(),
                ::testing::HasSubstr("Slurm job " + array_job + "_" + (shard + 6) + " (id "));
    EXPECT_THAT(read_text(root / "out" / shard / "slurm-job.txt"),
                ::testing::HasSubstr("Slurm job " + array_job + "_"));
  }
  EXPECT_THAT(a["machine"].get<std::string>(), ::testing::HasSubstr("Slurm job"));
  fs::remove_all(root / "out");
  fs::remove_all(whole);
}

}  // namespace
}  // namespace maintbot::cli
