// `maintbot run --faults` and a scenario's `faults:` section (issue 9): bad input exits 2 saying
// where and why; a faulted run reports every fault with its detection and recovery.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "maintbot/cli/commands.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

// A copy of the peg scenario with `extra` appended to its assembly.yaml.
fs::path peg_with(const std::string& folder, const std::string& extra) {
  const fs::path dir = fs::temp_directory_path() / folder;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(fs::path(MAINTBOT_SOURCE_DIR) / "scenarios" / "peg_in_hole" / "assembly.yaml");
  std::ofstream out(dir / "assembly.yaml");
  out << in.rdbuf() << "\n" << extra;
  return dir;
}

TEST(FaultsCli, UnknownFaultClassExitsTwoNamingIt) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"run", "peg_in_hole", "--faults", "grasp_slip,gremlins"}, out, err),
            kBadInput);
  EXPECT_NE(err.str().find("unknown fault class 'gremlins'"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());
}

TEST(FaultsCli, MalformedFaultsSectionExitsTwoWithFileLineColumn) {
  const fs::path dir =
      peg_with("maintbot_faults_cli_bad", "faults:\n  - {kind: cam_out, when: now}\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"run", dir.string(), "--trials", "1"}, out, err), kBadInput);
  const std::string file = (dir / "assembly.yaml").string();
  EXPECT_NE(err.str().find(file + ":"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("fault: unknown key 'when' (allowed: kind, component)"),
            std::string::npos)
      << err.str();
  // validate accepts the section's presence (the model does not read it) but run checks it.
  std::ostringstream vout, verr;
  EXPECT_EQ(run_cli({"validate", dir.string()}, vout, verr), kSuccess) << verr.str();
  fs::remove_all(dir);
}

TEST(FaultsCli, AFaultedRunCannotBeJournaled) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"run", "peg_in_hole", "--faults", "ft_spikes", "--journal",
                     (fs::temp_directory_path() / "maintbot_faults_cli.sqlite").string()},
                    out, err),
            kBadInput);
  EXPECT_NE(err.str().find("cannot be journaled"), std::string::npos) << err.str();
}

// The scenario's own faults are injected in every trial; the report lists each with its
// detection and recovery, and the safety record of the run.
TEST(FaultsCli, ScenarioFaultsAreInjectedAndReported) {
  const fs::path dir = peg_with("maintbot_faults_cli_ok", "faults: [ft_spikes]\n");
  const fs::path report_dir = fs::temp_directory_path() / "maintbot_faults_cli_report";
  fs::remove_all(report_dir);
  std::ostringstream out, err;
  const int code = run_cli({"run", dir.string(), "--trials", "1", "--seed", "2", "--perception",
                            "noise_model", "--out", report_dir.string()},
                           out, err);
  EXPECT_TRUE(code == kSuccess || code == kTaskFailed) << err.str();
  std::ifstream in(report_dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  ASSERT_EQ(report["fault_campaign"].size(), 1u);
  EXPECT_EQ(report["fault_campaign"][0]["fault"], "ft_spikes");
  const nlohmann::json& t = report["scenarios"]["peg_in_hole/ft_spikes"]["trials"][0];
  ASSERT_EQ(t["faults"].size(), 1u);
  const nlohmann::json& f = t["faults"][0];
  EXPECT_EQ(f["fault"], "ft_spikes");
  EXPECT_TRUE(f["detected"].get<bool>());
  // 2 spikes a second over a run of about 50 s: about a hundred kept out by the filter.
  EXPECT_GT(t["ft_spikes_rejected"].get<int>(), 40);
  EXPECT_EQ(t["safety"]["violations"]["non_finite_command"], 0);
  EXPECT_NE(out.str().find("ft_spikes"), std::string::npos);
  fs::remove_all(dir);
  fs::remove_all(report_dir);
}

}  // namespace
}  // namespace maintbot::cli
