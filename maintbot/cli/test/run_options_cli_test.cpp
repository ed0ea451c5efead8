// `maintbot run`'s perception, path-planner and variant options (issue 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "maintbot/cli/commands.hpp"

namespace maintbot::cli {
namespace {

// The valve with a screw missing and the block turned: the report says what perception found
// and that the plan leaves the screw out (whether the run then succeeds is up to the contact
// skills; exit 1 is a task failure, never bad input).
TEST(RunOptionsCli, MissingScrewVariantIsPerceivedAndLeftOutOfThePlan) {
  const auto dir = std::filesystem::temp_directory_path() / "maintbot_run_variant_cli_test";
  std::filesystem::remove_all(dir);
  std::ostringstream out, err;
  const int code = run_cli({"run", "valve", "--trials", "1", "--seed", "5", "--variant",
                            "missing_screw", "--path-planner", "rrt_connect", "--out", dir.string()},
                           out, err);
  EXPECT_TRUE(code == kSuccess || code == kTaskFailed) << err.str();
  std::ifstream in(dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  const nlohmann::json& t = report["scenarios"]["valve"]["trials"][0];
  EXPECT_NE(t["variant"].get<std::string>().find("screw_1 missing"), std::string::npos);
  const std::vector<std::string> plan = t["plan"].get<std::vector<std::string>>();
  EXPECT_EQ(std::count(plan.begin(), plan.end(), "screw_1"), 0);
  EXPECT_EQ(std::count(plan.begin(), plan.end(), "valve"), 1);
  EXPECT_EQ(t["perception"]["method"], "rendered");
  for (const nlohmann::json& c : t["perception"]["components"]) {
    if (c["component"] == "screw_1") {
      EXPECT_EQ(c["status"], "absent");
    } else if (c["component"] == "valve") {
      EXPECT_EQ(c["status"], "displaced");
    }
  }
  EXPECT_EQ(t["paths"]["method"], "rrt_connect");
  EXPECT_GE(t["paths"]["queries"].get<int>(), 1);
}

TEST(RunOptionsCli, BadChoicesAreBadInput) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"run", "valve", "--perception", "psychic"}, out, err), kBadInput);
  EXPECT_EQ(run_cli({"run", "valve", "--path-planner", "teleport"}, out, err), kBadInput);
  EXPECT_EQ(run_cli({"run", "valve", "--variant", "missing_valve"}, out, err), kBadInput);
  // The peg has no screw to leave out.
  EXPECT_EQ(run_cli({"run", "peg_in_hole", "--variant", "missing_screw"}, out, err), kBadInput);
}

}  // namespace
}  // namespace maintbot::cli
