// `maintbot run`: one short trial on the simulated cell takes the peg out and puts it back, writes
// both report files with the documented shape, and the time split by control mode adds up to
// t_exe.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "maintbot/cli/commands.hpp"
#include "maintbot/report/report.hpp"

namespace maintbot::cli {
namespace {

// Every component of the trial's final state is back within the trial's tolerance, and 2 mm;
// screws down on their seats and the hose latched (`fastened`, where it applies).
void expect_all_back(const nlohmann::json& trial, bool fastened = true) {
  ASSERT_FALSE(trial["final_state"].empty());
  for (const auto& c : trial["final_state"]) {
    EXPECT_TRUE(c["within_tolerance"].get<bool>()) << c.dump();
    EXPECT_LT(c["position_error"].get<double>(), 0.002) << c.dump();
    if (fastened && c.contains("fastened")) {
      EXPECT_TRUE(c["fastened"].get<bool>()) << c.dump();
    }
  }
}

TEST(RunCli, OneTrialWritesAReportWhoseModeTimesAddUp) {
  const auto dir = std::filesystem::temp_directory_path() / "maintbot_run_cli_test";
  std::filesystem::remove_all(dir);
  std::ostringstream out, err;
  const int code = run_cli(
      {"run", "peg_in_hole", "--trials", "1", "--seed", "3", "--out", dir.string(), "--json"}, out,
      err);
  // The peg is taken out and put back in the simulated cell: the task succeeds (exit 0) and the
  // final state is right (issue 7's end-to-end test; the sim is deterministic for a seed).
  EXPECT_EQ(code, kSuccess) << err.str();
  ASSERT_TRUE(std::filesystem::exists(dir / "report.html"));
  std::ifstream in(dir / "report.json");
  const nlohmann::json file = nlohmann::json::parse(in);
  EXPECT_EQ(report::check_shape(file), "");
  const nlohmann::json printed = nlohmann::json::parse(out.str());  // --json: one document
  EXPECT_EQ(printed, file);
  const auto& s = file["scenarios"]["peg_in_hole"];
  ASSERT_EQ(s["trials"].size(), 1u);
  const auto& t = s["trials"][0];
  // DESIGN.md: every control cycle counts to exactly one mode, so the modes add up to t_exe
  // (within one 1 ms control cycle of the fast profile).
  const double sum = t["t_path"].get<double>() + t["t_vsc"].get<double>() +
                     t["t_ftc"].get<double>() + t["t_n"].get<double>();
  EXPECT_NEAR(sum, t["t_exe"].get<double>(), 1e-3);
  EXPECT_GT(t["t_exe"].get<double>(), 0.0);
  // Issue 17: the wall time of perception and planning is in t_n, as the robot stands still
  // while it computes: the survey's (rendering, map, localization), the task plan's, every path
  // query's and every look's, no more and no less.
  double compute_ms = t["planning_time_ms"].get<double>() + t["replanning_ms"].get<double>() +
                      t["perception"]["compute_ms"].get<double>() +
                      t["paths"]["t_plan_ms"].get<double>();
  for (const auto& look : t["perception"]["looks"]) compute_ms += look["compute_ms"].get<double>();
  EXPECT_NEAR(t["t_compute"].get<double>(), compute_ms / 1000.0, 1e-9);
  EXPECT_GT(t["perception"]["compute_ms"].get<double>(), 0.0);  // rendered: it took time
  EXPECT_GT(t["paths"]["queries"].get<int>(), 0);
  EXPECT_LT(t["t_compute"].get<double>(), t["t_n"].get<double>());
  EXPECT_NEAR(s["t_compute"]["mean"].get<double>(), t["t_compute"].get<double>(), 1e-12);
  EXPECT_EQ(code == kSuccess, t["success"].get<bool>());
  expect_all_back(t);
  // The kinematic lower bound (issue 21): below what the run took, its modes adding up, every
  // motion's goal reached by the IK; the scenario's ratio is t_exe over it.
  const double bound = t["t_lower_bound"].get<double>();
  const auto& b = t["lower_bound"];
  EXPECT_GT(bound, 5.0);
  EXPECT_LT(bound, t["t_exe"].get<double>());
  EXPECT_NEAR(b["t_path"].get<double>() + b["t_vsc"].get<double>() + b["t_ftc"].get<double>() +
                  b["t_n"].get<double>(),
              bound, 1e-9);
  EXPECT_EQ(b["ik_misses"].get<int>(), 0);
  EXPECT_NEAR(s["ratio_to_bound"].get<double>(), t["t_exe"].get<double>() / bound, 1e-9);
}

TEST(RunCli, TheCapIsUnscrewedInWristStrokesStoredAndScrewedBackOn) {
  // Two turns of a 3 mm thread: the gripper turns the cap in strokes cut to the wrist's ±120°,
  // compliant across the thread and along it, and the cap that meets its thread slightly
  // tilted is drawn onto the axis as it is screwed in.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("maintbot_run_cli_cap_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::ostringstream out, err;
  const int code =
      run_cli({"run", "cooling_lubricant", "--trials", "1", "--seed", "1", "--out", dir.string()},
              out, err);
  EXPECT_EQ(code, kSuccess) << err.str();
  std::ifstream in(dir / "report.json");
  const nlohmann::json file = nlohmann::json::parse(in);
  const auto& t = file["scenarios"]["cooling_lubricant"]["trials"][0];
  EXPECT_TRUE(t["success"].get<bool>()) << t["reason"];
  expect_all_back(t);
  // Most of the time is the transfers; the turning is force-controlled and under a minute.
  EXPECT_GT(t["t_ftc"].get<double>(), 10.0);
  EXPECT_LT(t["t_ftc"].get<double>(), 60.0);
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// Fast trials of a scenario (and variant), seeds seed..seed+trials-1; the run's exit code checked.
nlohmann::json run_trials(const std::string& scenario, const std::string& variant,
                          const std::string& seed, int trials, int expected_code) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("maintbot_run_cli_" + scenario + "_" + variant + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::ostringstream out, err;
  const int code = run_cli({"run", scenario, "--trials", std::to_string(trials), "--seed", seed,
                            "--variant", variant, "--out", dir.string()},
                           out, err);
  EXPECT_EQ(code, expected_code) << err.str();
  std::ifstream in(dir / "report.json");
  const nlohmann::json file = nlohmann::json::parse(in);
  std::filesystem::remove_all(dir);
  return file["scenarios"][scenario]["trials"];
}

// One fast trial of a scenario (and variant) that must take everything out and put it back.
nlohmann::json run_one_trial(const std::string& scenario, const std::string& variant,
                             const std::string& seed, int expected_code = kSuccess) {
  return run_trials(scenario, variant, seed, 1, expected_code)[0];
}

// Two screws out and into storage, the plate off onto its post; then the plate back, and each
// screw taken from storage on the bit, caught at its hole's entry and turned in to its seat.
TEST(RunCli, ThePanelsScrewsComeOutAndGoBackFromStorage) {
  const nlohmann::json t = run_one_trial("panel", "none", "1");
  EXPECT_TRUE(t["success"].get<bool>()) << t["reason"];
  expect_all_back(t);
}

// The hose pulled from its push-in port and stood in storage, the two screws, the block; then
// all of it back, the hose taken upright from storage and pushed in until its retention clicks.
TEST(RunCli, TheValveIsExchangedAndItsHosePluggedBackIn) {
  const nlohmann::json t = run_one_trial("valve", "none", "1");
  EXPECT_TRUE(t["success"].get<bool>()) << t["reason"];
  expect_all_back(t);
}

// Issue 8's variant: screw_1 gone and the block turned 6 degrees about screw_2. Perception finds
// the screw absent and the block displaced; the plan leaves the screw out; the block and its hose
// go back where they were found, not where the CAD prior has them, and the screw down on its
// seat. The hose goes in right after the block, with the gripper still on; it latches, and stays
// latched while screw_2 then draws the block on. It latched on none of seeds 1-4 while the cell's
// latch let go under any axial load over its 15 N, the insertion's push included, and on three
// of them while the depth frames were 0.3-0.4 mm off.
TEST(RunCli, AValveWithAScrewMissingAndTheBlockTurnedIsDoneAsFoundTheHoseLatchingOnEachSeed) {
  const nlohmann::json trials = run_trials("valve", "missing_screw", "1", 4, kSuccess);
  ASSERT_EQ(trials.size(), 4u);
  for (const auto& t : trials) {
    EXPECT_TRUE(t["success"].get<bool>()) << t["seed"] << ": " << t["reason"];
    EXPECT_EQ(t["plan"], nlohmann::json({"hose", "screw_2", "valve"}));
    expect_all_back(t, false);
    for (const auto& c : t["final_state"]) {
      if (c["component"] == "screw_2" || c["component"] == "hose") {
        EXPECT_TRUE(c["fastened"].get<bool>()) << t["seed"] << ": " << c.dump();
      }
    }
  }
}

TEST(RunCli, UnknownProfileIsBadInput) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"run", "valve", "--profile", "slow"}, out, err), kBadInput);
  EXPECT_EQ(run_cli({"run", "no_such_scenario"}, out, err), kBadInput);
}

}  // namespace
}  // namespace maintbot::cli
