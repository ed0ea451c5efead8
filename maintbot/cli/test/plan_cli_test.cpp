// `maintbot plan`: both plans with tools and directions, sdof and timing as one JSON document;
// a readable text plan; interlocked assemblies exit 2 naming components and contacts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "maintbot/cli/commands.hpp"
#include "cli_test_support.hpp"

namespace maintbot::cli {
namespace {

using test::Result;
using test::run;

// Fig. 11's valve task, the hose first (its retention pull would lift the unscrewed valve):
// the hose with the gripper, the screws with the screwdriver, the block with the gripper; the
// assembly, directions negated, keeps the gripper for the block and the hose, then screws: four
// tool fetches over the whole program.
TEST(PlanCli, ValveJsonHasBothPlansWithToolsAndDirections) {
  const Result r = run({"plan", "valve", "--json"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& d = j["disassembly"];
  ASSERT_EQ(d.size(), 8u);
  EXPECT_EQ(d[0]["mp"], "pull");
  EXPECT_EQ(d[0]["component"], "hose");
  EXPECT_EQ(d[0]["tool"], "gripper");
  for (int k : {2, 4}) {
    EXPECT_EQ(d[k]["mp"], "twist");
    EXPECT_EQ(d[k]["tool"], "screwdriver");
    EXPECT_THAT(d[k]["component"].get<std::string>(), ::testing::StartsWith("screw_"));
    EXPECT_EQ(d[k]["direction"], nlohmann::json({0.0, 0.0, 1.0}));
    EXPECT_EQ(d[k + 1]["mp"], "put");
  }
  EXPECT_EQ(d[6]["mp"], "move");
  EXPECT_EQ(d[6]["component"], "valve");
  const nlohmann::json& a = j["assembly"];
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a[0]["component"], "valve");
  EXPECT_EQ(a[3]["mp"], "pull");
  EXPECT_EQ(a[3]["component"], "hose");
  EXPECT_EQ(a[3]["direction"][2].get<double>(), -1.0);
  for (int k : {5, 7}) {
    EXPECT_EQ(a[k]["mp"], "twist");
    EXPECT_EQ(a[k]["tool"], "screwdriver");
    EXPECT_EQ(a[k]["direction"][2].get<double>(), -1.0);
  }
  EXPECT_EQ(j["tool_fetches"], 4);
  EXPECT_EQ(j["sdof"]["valve"], "fix");
  EXPECT_EQ(j["sdof"]["screw_1"], "rot");
  EXPECT_EQ(j["sdof"]["hose"], "lin");
  EXPECT_EQ(j["sdof"]["manifold"], "fix");
  EXPECT_GE(j["planning_time_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["mp_count"], 16);
}

TEST(PlanCli, TextPlanIsReadable) {
  const Result r = run({"plan", "panel"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("plan 'panel'"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("disassembly (6 MP)"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("assembly (6 MP)"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("plate            fix"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("twist screw_"));
}

TEST(PlanCli, InterlockedAssemblyExitsTwoNamingComponentsAndContacts) {
  const Result r = run(
      {"plan", std::string(MAINTBOT_SOURCE_DIR) + "/maintbot/planning/test/data/interlocked.yaml",
       "--json"});
  EXPECT_EQ(r.code, kBadInput);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, ::testing::HasSubstr("interlocked assembly"));
  for (const char* s : {"plate_a", "plate_b", "a_tab_over_b", "b_tab_over_a"}) {
    EXPECT_THAT(r.err, ::testing::HasSubstr(s));
  }
}

TEST(PlanCli, TextPrintsPitchesInMillimetres) {
  // Valve's M4 screws: 0.7 mm per turn; in metres to four places it read 0.0007 m.
  const Result r = run({"plan", "valve"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("pitch 0.70 mm"));
  EXPECT_THAT(r.out, ::testing::Not(::testing::HasSubstr("pitch 0.0007 m")));
}

TEST(PlanCli, BadInputExitsTwo) {
  EXPECT_EQ(run({"plan"}).code, kBadInput);
  EXPECT_EQ(run({"plan", "no_such_scenario"}).code, kBadInput);
  const Result r = run({"plan", std::string(MAINTBOT_TEST_DATA_DIR) + "/unknown_key.yaml"});
  EXPECT_EQ(r.code, kBadInput);
  EXPECT_THAT(r.err, ::testing::HasSubstr("unknown key"));
}

}  // namespace
}  // namespace maintbot::cli
