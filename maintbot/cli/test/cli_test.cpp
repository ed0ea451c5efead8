// The command-line contract of DESIGN.md: exit codes 0/1/2, errors as file:line:col on stderr,
// --json prints exactly one JSON document on stdout.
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

TEST(Cli, ValidateValvePrintsSummaryAndExitsZero) {
  const Result r = run({"validate", std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/valve/assembly.yaml"});
  EXPECT_EQ(r.code, kSuccess) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("assembly 'valve'"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("screw_1"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("components (5)"));
}

TEST(Cli, ValidateAcceptsAScenarioName) {
  EXPECT_EQ(run({"validate", "peg_in_hole"}).code, kSuccess);
}

TEST(Cli, ValidateJsonIsOneDocument) {
  const Result r = run({"validate", "panel", "--json"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["name"], "panel");
  EXPECT_EQ(j["components"].size(), 4u);
}

TEST(Cli, MalformedFileGivesLocationOnStderrAndExitTwo) {
  const std::string file = std::string(MAINTBOT_TEST_DATA_DIR) + "/unknown_key.yaml";
  const Result r = run({"validate", file});
  EXPECT_EQ(r.code, kBadInput);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, ::testing::StartsWith(file + ":7:5: "));
  EXPECT_THAT(r.err, ::testing::HasSubstr("unknown key 'colour'"));
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run({}).code, kBadInput);
  EXPECT_EQ(run({"frobnicate"}).code, kBadInput);
  EXPECT_EQ(run({"validate"}).code, kBadInput);
  EXPECT_EQ(run({"validate", "no_such_scenario"}).code, kBadInput);
}

TEST(Cli, HelpExitsZero) {
  const Result r = run({"--help"});
  EXPECT_EQ(r.code, kSuccess);
  EXPECT_THAT(r.out, ::testing::HasSubstr("validate"));
}

}  // namespace
}  // namespace maintbot::cli
