// `maintbot program`: the skill-primitive program of the paper's Fig. 11 for the nominal state.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
  // Gripper (hose), screwdriver (screws), gripper (valve) taking it apart; the gripper stays on
  // for the valve and the hose, then the screwdriver: four tool fetches. Not three: the screws
  // before the hose would let its 15 N pull lift the loose valve.
  EXPECT_EQ(get_tool, 4);
  EXPECT_GT(fine, 0);
  EXPECT_EQ(j.front()["ap"], "getTool");
  EXPECT_EQ(j.front()["rule"].get<std::string>().substr(0, 3), "(9)");
  EXPECT_EQ(j.back()["ap"], "putTool");
}

// The other scenarios' fetches, with the tool the disassembly ends with kept for the assembly:
// panel screwdriver, gripper (plate out and back), screwdriver; peg and cap one gripper.
TEST(ProgramCli, ToolFetchesOfTheOtherScenarios) {
  for (const auto& [name, want] : std::vector<std::pair<std::string, int>>{
           {"panel", 3}, {"peg_in_hole", 1}, {"cooling_lubricant", 1}}) {
    std::ostringstream out, err;
    ASSERT_EQ(run_cli({"program", name, "--json"}, out, err), kSuccess) << err.str();
    int get_tool = 0;
    for (const auto& ap : nlohmann::json::parse(out.str())) get_tool += ap["ap"] == "getTool";
    EXPECT_EQ(get_tool, want) << name;
  }
}

TEST(ProgramCli, JsonNamesTheRuleEquationOfEachAp) {
  std::ostringstream out, err;
  ASSERT_EQ(run_cli({"program", "peg_in_hole", "--json"}, out, err), kSuccess) << err.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  ASSERT_TRUE(j.is_array());
  for (const auto& ap : j) {
    ASSERT_TRUE(ap.contains("rule_equation")) << ap["ap"];
    const std::string rule = ap["rule"];
    if (rule.rfind("(4) processObj", 0) == 0) {
      EXPECT_TRUE(ap["rule_equation"].is_null());  // decided by the MP's process, not a rule
    } else {
      // The label's number is the rule's: "(11) p_g != p_robot" carries 11.
      EXPECT_EQ(ap["rule_equation"].get<int>(), std::stoi(rule.substr(1))) << rule;
    }
  }
  EXPECT_EQ(j.front()["rule_equation"], 9);
  EXPECT_EQ(j.back()["rule_equation"], 10);
}

TEST(ProgramCli, TextPrintsTheSequencesAndTheRulesAfterTheListing) {
  std::ostringstream out, err;
  ASSERT_EQ(run_cli({"program", "peg_in_hole"}, out, err), kSuccess) << err.str();
  const std::string text = out.str();
  const std::size_t listing_end = text.find("decomposition (section V-C)");
  ASSERT_NE(listing_end, std::string::npos);
  EXPECT_NE(text.rfind("(13) C_{i+1} != C_i", listing_end), std::string::npos);  // the listing
  using ::testing::HasSubstr;
  const std::string tables = text.substr(listing_end);
  EXPECT_THAT(
      tables,
      HasSubstr("(4) MP^C → [getTool_i] [getObj] move {processObj} move put [putTool_i]\n"));
  EXPECT_THAT(tables, HasSubstr("(5) move → [roughPos] [finePos]\n"));
  EXPECT_THAT(tables, HasSubstr("(6) put → [putObj_j] [move]\n"));
  for (const char* label : {"(9) tool_i != tool_{i-1}", "(10) tool_{i+1} != tool_i",
                            "(10) MP_{i+1} = {}", "(11) p_g != p_robot", "(12) p_g != p_vp",
                            "(13) C_{i+1} != C_i", "(14) MP in assemblySequence"}) {
    EXPECT_THAT(tables, HasSubstr(label));
  }
}

TEST(ProgramCli, BadScenarioExitsTwo) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"program", "no_such_scenario"}, out, err), kBadInput);
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace maintbot::cli
