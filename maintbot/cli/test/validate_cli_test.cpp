// `maintbot validate` on geometric errors (issue 19, item 6): exit 2 with file:line:col and the
// measured figure, --lenient turns them into warnings (exit 0), --json prints a document on
// errors too. The corpus files' contacts sit at the lines asserted here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_support.hpp"
#include "maintbot/cli/commands.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;
using test::Result;
using test::run;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string corpus(const std::string& name) {
  return std::string(MAINTBOT_TEST_DATA_DIR) + "/" + name + ".yaml";
}

struct GeometryCase {
  std::string file;
  std::string location;  // line:col of the contact
  std::string figure;    // what the message must say, with its number
};

class ValidateGeometry : public ::testing::TestWithParam<GeometryCase> {};

TEST_P(ValidateGeometry, IsAnErrorAtTheContactWithItsFigure) {
  const GeometryCase& c = GetParam();
  const Result r = run({"validate", corpus(c.file)});
  EXPECT_EQ(r.code, kBadInput);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_THAT(r.err, StartsWith(corpus(c.file) + ":" + c.location + ": contact "));
  EXPECT_THAT(r.err, HasSubstr(c.figure));
  EXPECT_THAT(r.err, HasSubstr("tolerance 0.500 mm"));
  EXPECT_THAT(r.err, HasSubstr("1 geometric error (--lenient makes them warnings)"));
}

TEST_P(ValidateGeometry, LenientMakesItAWarningAndExitsZero) {
  const GeometryCase& c = GetParam();
  const Result r = run({"validate", corpus(c.file), "--lenient"});
  EXPECT_EQ(r.code, kSuccess) << r.err;
  EXPECT_THAT(r.err, StartsWith(corpus(c.file) + ":" + c.location + ": warning: contact "));
  EXPECT_THAT(r.err, HasSubstr(c.figure));
  EXPECT_THAT(r.out, HasSubstr("valid, with 1 geometric warning\n"));
}

TEST_P(ValidateGeometry, JsonListsTheErrorOnStdoutAndExitsTwo) {
  const GeometryCase& c = GetParam();
  const Result r = run({"validate", corpus(c.file), "--json"});
  EXPECT_EQ(r.code, kBadInput);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], false);
  ASSERT_EQ(j["errors"].size(), 1u);
  const nlohmann::json& e = j["errors"][0];
  EXPECT_EQ(e["file"], corpus(c.file));
  EXPECT_EQ(std::to_string(e["line"].get<int>()) + ":" + std::to_string(e["col"].get<int>()),
            c.location);
  EXPECT_THAT(e["message"].get<std::string>(), HasSubstr(c.figure));
  EXPECT_TRUE(j["warnings"].empty());
}

TEST_P(ValidateGeometry, JsonWithLenientListsItAsAWarning) {
  const GeometryCase& c = GetParam();
  const Result r = run({"validate", corpus(c.file), "--json", "--lenient"});
  EXPECT_EQ(r.code, kSuccess) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], true);
  EXPECT_TRUE(j["errors"].empty());
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_THAT(j["warnings"][0]["message"].get<std::string>(), HasSubstr(c.figure));
  EXPECT_THAT(r.err, HasSubstr("warning: contact"));
}

INSTANTIATE_TEST_SUITE_P(
    Issue19, ValidateGeometry,
    ::testing::Values(
        GeometryCase{"cover_above_gasket", "29:5",
                     "planes 'cover.bottom' and 'gasket.top' are 10.000 mm apart, a gap"},
        GeometryCase{"screw_off_axis", "22:5",
                     "'screw.shaft' is 5.000 mm off the axis of 'block.thread'"},
        GeometryCase{"thread_longer_than_screw", "20:5",
                     "thread_length 500.000 mm is longer than screw 'screw' is along the axis "
                     "(26.000 mm"}),
    [](const ::testing::TestParamInfo<GeometryCase>& param) { return param.param.file; });

TEST(ValidateJson, AStructuralErrorIsADocumentOnStdoutToo) {
  const std::string file = corpus("unknown_key");
  const Result r = run({"validate", file, "--json"});
  EXPECT_EQ(r.code, kBadInput);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], false);
  ASSERT_EQ(j["errors"].size(), 1u);
  EXPECT_EQ(j["errors"][0]["line"], 7);
  EXPECT_EQ(j["errors"][0]["col"], 5);
  EXPECT_THAT(j["errors"][0]["message"].get<std::string>(), HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(r.err, StartsWith(file + ":7:5: "));
}

TEST(ValidateJson, ASoundModelIsValidWithoutErrorsOrWarnings) {
  const Result r = run({"validate", "valve", "--json"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], true);
  EXPECT_TRUE(j["errors"].empty());
  EXPECT_TRUE(j["warnings"].empty());
}

// Every scenario shipped in scenarios/ passes without --lenient.
TEST(ValidateScenarios, EveryShippedScenarioIsValidWithoutLenient) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MAINTBOT_SOURCE_DIR) / "scenarios")) {
    if (!fs::is_regular_file(entry.path() / "assembly.yaml")) continue;
    ++n;
    const Result r = run({"validate", entry.path().string()});
    EXPECT_EQ(r.code, kSuccess) << entry.path() << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
  EXPECT_GE(n, 5u);
}

// plan and program take --lenient too; without it the geometric error stops them at exit 2.
TEST(ValidateGeometryElsewhere, PlanAndProgramRefuseTheGapUnlessLenient) {
  const std::string file = corpus("cover_above_gasket");
  for (const char* command : {"plan", "program"}) {
    const Result strict = run({command, file});
    EXPECT_EQ(strict.code, kBadInput) << command;
    EXPECT_THAT(strict.err, StartsWith(file + ":29:5: contact 'cover_on_gasket'")) << command;
    EXPECT_THAT(strict.err, HasSubstr("10.000 mm apart")) << command;
    const Result lenient = run({command, file, "--lenient"});
    EXPECT_THAT(lenient.err, StartsWith(file + ":29:5: warning: contact 'cover_on_gasket'"))
        << command;
    EXPECT_NE(lenient.code, kBadInput) << command << ": " << lenient.err;
  }
  const Result json = run({"plan", file, "--lenient", "--json"});
  ASSERT_EQ(json.code, kSuccess) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["warnings"][0]["line"], 29);
}

}  // namespace
}  // namespace maintbot::cli
