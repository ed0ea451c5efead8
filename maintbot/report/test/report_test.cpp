#include "maintbot/report/report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "maintbot/report/svg.hpp"

namespace maintbot::report {
namespace {

experiments::CampaignResult sample_campaign() {
  experiments::CampaignResult c;
  c.profile = "fast";
  c.seed = 7;
  c.trials_per_scenario = 2;
  std::vector<experiments::TrialRecord> trials(2);
  for (int i = 0; i < 2; ++i) {
    trials[i].index = i;
    trials[i].success = i == 0;
    trials[i].failure_cause = i == 0 ? "" : "device";
    trials[i].times = {10.0 + i, 2.0, 5.0, 1.0};
    trials[i].t_exe = trials[i].times.total();
    trials[i].mp_count = 8;
  }
  c.scenarios.push_back(experiments::aggregate("valve", trials));
  experiments::AdmittanceResponse a;
  a.F_des = 10;
  a.t = {0, 1};
  a.force = {0, 10};
  a.command = {0, 0};
  c.admittance.push_back(a);
  return c;
}

TEST(Report, JsonHasTheDocumentedShape) {
  const nlohmann::json j = to_json(sample_campaign());
  EXPECT_EQ(check_shape(j), "");
  EXPECT_EQ(j["profile"], "fast");
  const auto& v = j["scenarios"]["valve"];
  // Mean over the two trials: t_path 10 and 11 → 10.5 ± 0.707 (sample std).
  EXPECT_DOUBLE_EQ(v["t_path"]["mean"].get<double>(), 10.5);
  EXPECT_NEAR(v["t_path"]["std"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(v["success_rate"].get<double>(), 0.5);
  EXPECT_EQ(v["failures"]["device"], 1);
  EXPECT_EQ(v["paper"]["mp_count"], 12);
  EXPECT_EQ(v["trials"].size(), 2u);
}

TEST(Report, ShapeCheckNamesWhatIsMissing) {
  nlohmann::json j = to_json(sample_campaign());
  j["scenarios"]["valve"].erase("t_vsc");
  EXPECT_THAT(check_shape(j), ::testing::HasSubstr("scenarios.valve.t_vsc"));
  j = to_json(sample_campaign());
  j["scenarios"]["valve"]["success_rate"] = 1.5;
  EXPECT_THAT(check_shape(j), ::testing::HasSubstr("success_rate"));
}

TEST(Report, HtmlNeedsNothingButTheFilesBesideIt) {
  const std::string html = to_html(sample_campaign());
  EXPECT_THAT(html, ::testing::HasSubstr("Table II"));
  EXPECT_THAT(html, ::testing::HasSubstr("<svg"));
  EXPECT_THAT(html, ::testing::HasSubstr("544.4"));  // the paper's valve t_exe beside ours
  // One script, the viewer beside the page (issue 22); nothing from a network.
  EXPECT_THAT(html, ::testing::HasSubstr("<script src=\"viewer.js\"></script>"));
  std::size_t scripts = 0;
  for (auto at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1))
    ++scripts;
  EXPECT_EQ(scripts, 1u);
  for (const char* remote : {"src=\"http", "href=\"http", "src=\"//", "url(http"}) {
    EXPECT_THAT(html, ::testing::Not(::testing::HasSubstr(remote)));
  }
  // Each trial's number opens its replay.
  EXPECT_THAT(html, ::testing::HasSubstr("href=\"#replay=valve.none.1\""));
}

TEST(Report, WritesBothFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "maintbot_report_test";
  std::filesystem::remove_all(dir);
  write_report(sample_campaign(), dir);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  // The bundled viewer: three.js and the viewer's own code, in one classic script.
  std::ifstream viewer(dir / "viewer.js");
  const std::string js{std::istreambuf_iterator<char>(viewer), std::istreambuf_iterator<char>()};
  EXPECT_GT(js.size(), 100'000u);
  EXPECT_THAT(js, ::testing::HasSubstr("MAINTBOT_REPLAYS"));
  EXPECT_THAT(js, ::testing::HasSubstr("WebGLRenderer"));
  EXPECT_THAT(js, ::testing::Not(::testing::HasSubstr("import ")));
  std::ifstream in(dir / "report.json");
  EXPECT_EQ(check_shape(nlohmann::json::parse(in)), "");
}

TEST(Svg, NiceTicksCoverTheRangeWithRoundSteps) {
  const auto t = nice_ticks(0.0, 27.0);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 5.0);
  EXPECT_LE(t.back(), 27.0);
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
}

}  // namespace
}  // namespace maintbot::report
