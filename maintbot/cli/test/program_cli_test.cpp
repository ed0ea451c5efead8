// `maintbot program`: the skill-primitive program of the paper's Fig. 11 for the nominal state.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "maintbot/cli/commands.hpp"

namespace maintbot::cli {
namespace {

TEST(ProgramCli, ValveJsonListsEveryApWithItsRule) {
  std::ostringstream out, err;
  ASSERT_EQ(run_cli({"program", "valve", "--json"}, out, err), kSuccess) << err.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  ASSERT_TRUE(j.is_array());
  int get_tool = 0, fine = 0;
  for (const auto& ap : j) {
    for (const char* key : {"ap", "frame", "control", "tool", "cmd", "stop", "rule"}) {
      EXPECT_TRUE(ap.contains(key)) << key;
    }
    if (ap["ap"] == "getTool") ++get_tool;
    if (ap["ap"] == "finePos") {
      ++fine;
      EXPECT_EQ(ap["frame"], "rgbd");  // eq. (8)
      EXPECT_EQ(ap["control"], "(vsc vsc vsc vsc vsc vsc)");
    }
  }
  // Gripper (hose), screwdriver (screws), gripper (valve) taking it apart; gripper (valve),
  // screwdriver, gripper (hose) putting it back: six tool fetches.
  EXPECT_EQ(get_tool, 6);
  EXPECT_GT(fine, 0);
  EXPECT_EQ(j.front()["ap"], "getTool");
  EXPECT_EQ(j.front()["rule"].get<std::string>().substr(0, 3), "(9)");
  EXPECT_EQ(j.back()["ap"], "putTool");
}

TEST(ProgramCli, BadScenarioExitsTwo) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"program", "no_such_scenario"}, out, err), kBadInput);
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace maintbot::cli
