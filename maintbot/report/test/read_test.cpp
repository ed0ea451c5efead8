// report.json read back (issue 23): a campaign written, read and written again is the same
// document to the byte, and what is not a report is refused naming the file and the field.
#include "maintbot/report/read.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/experiments/record_json.hpp"
#include "maintbot/report/report.hpp"

namespace maintbot::report {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// A trial with every field set to a value of its own, so that a field lost or swapped on the way
// back shows in the document.
experiments::TrialRecord full_trial(int index, bool success) {
  experiments::TrialRecord t;
  t.index = index;
  t.seed = 1000u + static_cast<unsigned>(index);
  t.success = success;
  t.failure_cause = success ? "" : "sense_and_control";
  t.reason = success ? "" : "finePos: features lost";
  t.t_compute = 0.125 + 0.01 * index;  // inside t_n
  t.times = {37.7 + index, 0.2, 5.1, 0.3 + 1e-17 + t.t_compute};
  t.t_exe = t.times.total();
  t.lower_bound = {12.5 + index, {7.25, 0.05, 3.5 + 1e-17, 1.7}, 0.35, index};
  t.mp_count = 4;
  t.ap_count = 31 + index;
  t.planning_time_ms = 0.47;
  t.replanning_ms = 3.25;
  t.wall_time_s = 11.25;
  t.variant = index == 1 ? "screw_1 missing" : "";
  t.plan = {"peg", "cover"};
  t.perception = {"rendered", 7, 0.83, 8.1, 2345.6, 812.5, 4.2e-4, 1.3e-3, {}, {}};
  t.perception.looks.push_back({3.5, "peg", "grasp_lost", 2, 6.25, 41.5, "displaced", 0.87});
  t.perception.components.push_back({"peg", "present", true, 4.2e-4, 1.3e-3});
  t.perception.components.push_back({"cover", "absent", false, 0.0, 0.0});
  t.paths = {"rrt_connect", 3, 1, 150.25, {16.5, 45.0, 88.75}};
  t.events.push_back({"peg", "sense_and_control", "features_lost", "no marker", "fall back", 12.5});
  t.final_state.push_back({"peg", 3.1e-4, 2.0e-3, true, std::nullopt});
  t.final_state.push_back({"cover", 4.1e-3, 0.2, false, std::nullopt});
  t.final_state.push_back({"screw_1", 2.0e-4, 1.0e-3, true, false});  // back, not screwed down
  experiments::FaultRecord f;
  f.fault = "frame_drops";
  f.expected_class = "sense_and_control";
  f.target = "peg";
  f.injected = "camera frames dropped for 1.0 s";
  f.t_injected = 10.0;
  f.detected = true;
  f.detected_by = "features_lost";
  f.t_detected = 11.0;
  f.cause = "sense_and_control";
  f.recovery = "re-localized";
  f.outcome = "recovered";
  f.explanation = "";
  t.faults.push_back(f);
  t.safety.cycles = 43'300;
  t.safety.contact_force = 2;
  t.safety.joint_position = 0;
  t.safety.joint_velocity = 1;
  t.safety.non_finite_command = 0;
  t.safety.stale_not_stopped = 3;
  t.safety.peak_contact_force = 34.5;
  t.safety.max_velocity_ratio = 0.62;
  t.safety.min_position_margin = std::numeric_limits<double>::quiet_NaN();  // written as null
  t.safety.stale_episodes = 1;
  t.safety.longest_stop_s = 0.25;
  t.safety.first_violation = "contact force 81 N at 12.0 s";
  t.ft_spikes_rejected = 17;
  t.not_removed = {"screw_2: torque limit"};
  return t;
}

experiments::CampaignResult full_campaign() {
  experiments::CampaignResult c;
  c.profile = "paper";
  c.seed = 3;
  c.trials_per_scenario = 2;
  c.wall_time_s = 12.5;
  c.machine = "test machine";
  // Group order that is not alphabetical: only the shard block keeps it.
  c.scenarios.push_back(
      experiments::aggregate("valve", {full_trial(0, true), full_trial(1, false)}));
  c.scenarios.push_back(experiments::aggregate("peg_in_hole", {full_trial(0, true)}));
  c.scenarios.push_back(experiments::aggregate("peg_in_hole", {full_trial(1, false)}));
  c.scenarios.back().fault = "grasp_slip";
  experiments::AdmittanceResponse a;
  a.F_des = 20.0;
  a.t = {0.0, 0.001};
  a.force = {0.0, 19.999999999999996};
  a.command = {0.1, 1.0 / 3.0};
  a.settled_force = 19.99;
  c.admittance.push_back(a);
  experiments::IbvsRun r;
  r.pose = 4;
  r.start_offset = Vector3(0.0288675, 0.0288675, -0.0288675);
  r.t = {0.0, 0.05};
  r.path = {Vector3(0.1, 0.2, 0.3), Vector3(0.01, 0.02, 1.0 / 7.0)};
  r.features = {{{160.5, 120.25}, {10.0, 20.0}}, {{161.0, 119.0}, {11.0, 21.0}}};
  r.error_px = {2.5, 0.7};
  r.final_error = 6.6e-4;
  c.ibvs.push_back(r);
  c.shard = experiments::ShardInfo{
      {1, 3},
      {{"valve", "none"}, {"peg_in_hole", "none"}, {"peg_in_hole", "grasp_slip"}},
      "scenarios=valve,peg_in_hole trials=2"};
  return c;
}

TEST(ReadReport, ACampaignWrittenAndReadBackIsTheSameDocument) {
  // As on disk: the NaN is written as null.
  const json written = json::parse(to_json(full_campaign()).dump());
  ASSERT_EQ(check_shape(written), "");
  const experiments::CampaignResult read = campaign_from_json(written, "report.json");
  const json again = json::parse(to_json(read).dump());
  EXPECT_EQ(again.dump(), written.dump()) << json::diff(again, written).dump(1);
  // The campaign's group order comes back from the shard block, not from the sorted keys.
  ASSERT_EQ(read.scenarios.size(), 3u);
  EXPECT_EQ(read.scenarios[0].name, "valve");
  EXPECT_EQ(read.scenarios[2].fault, "grasp_slip");
  EXPECT_TRUE(std::isnan(read.scenarios[0].trials[0].safety.min_position_margin));
  // The HTML drawn from what was read is the HTML drawn from the original.
  EXPECT_EQ(to_html(read), to_html(full_campaign()));
}

TEST(ReadReport, ATrialRoundTripsToTheBit) {
  const experiments::TrialRecord t = full_trial(1, false);
  const experiments::TrialRecord back = experiments::trial_from_json(experiments::trial_to_json(t));
  EXPECT_EQ(back.times.idle, t.times.idle);  // 0.3 + 1e-17 is not 0.3: exact, not near
  EXPECT_EQ(back.seed, 1001u);
  EXPECT_EQ(experiments::trial_to_json(back).dump(), experiments::trial_to_json(t).dump());
}

TEST(ReadReport, WhatIsMissingOrOfTheWrongTypeIsNamedWithItsPath) {
  json j = to_json(full_campaign());
  j["scenarios"]["valve"]["trials"][1]["safety"]["violations"].erase("joint_velocity");
  try {
    (void)campaign_from_json(j, "shard-1/report.json");
    FAIL() << "a trial without safety.violations.joint_velocity was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shard-1/report.json"));
    EXPECT_THAT(e.what(),
                HasSubstr("scenarios.valve.trials[1].safety.violations.joint_velocity is missing"));
  }
  j = to_json(full_campaign());
  j["scenarios"]["peg_in_hole"]["trials"][0]["success"] = "yes";
  EXPECT_THROW((void)campaign_from_json(j), InputError);
  j = to_json(full_campaign());
  for (const int trials : {-2, 0, 1001, 2000000000}) {  // would size the merge's table
    j["trials_per_scenario"] = trials;
    EXPECT_THROW((void)campaign_from_json(j), InputError) << trials;
  }
  j = to_json(full_campaign());
  j["shard"]["index"] = 3;  // of 3 shards: 0..2
  EXPECT_THROW((void)campaign_from_json(j), InputError);
}

TEST(ReadReport, AFileThatIsNotAReportIsRefusedNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / "maintbot_read_report_test";
  std::filesystem::create_directories(dir);
  EXPECT_THROW((void)read_report(dir / "nothing_here"), InputError);
  std::ofstream(dir / "report.json") << "{\"profile\": \"fast\", ";
  try {
    (void)read_report(dir);
    FAIL() << "half a JSON document was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "report.json").string()));
    EXPECT_THAT(e.what(), HasSubstr("is not JSON"));
  }
  std::filesystem::remove_all(dir);
}

TEST(ReadReport, WithoutWallTimesRemovesOnlyTheMachinesMeasurements) {
  const json stripped = without_wall_times(to_json(full_campaign()));
  EXPECT_FALSE(stripped.contains("wall_time_s"));
  EXPECT_FALSE(stripped.contains("machine"));
  const json& trial = stripped["scenarios"]["valve"]["trials"][0];
  EXPECT_FALSE(trial.contains("wall_time_s"));
  EXPECT_FALSE(trial.contains("planning_time_ms"));
  EXPECT_FALSE(trial["perception"].contains("compute_ms"));
  EXPECT_FALSE(trial["paths"].contains("query_ms"));
  EXPECT_FALSE(trial.contains("replanning_ms"));
  EXPECT_FALSE(trial.contains("t_compute"));
  // Simulated times and outcomes stay; t_exe and t_n without the compute time in them.
  const experiments::TrialRecord t0 = full_trial(0, true);
  EXPECT_NEAR(trial["t_exe"].get<double>(), t0.t_exe - t0.t_compute, 1e-9);
  EXPECT_NEAR(trial["t_n"].get<double>(), 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(trial["t_path"].get<double>(), 37.7);
  EXPECT_DOUBLE_EQ(trial["perception"]["motion_time_s"].get<double>(), 8.1);
  EXPECT_EQ(trial["paths"]["queries"], 3);
}

// Two runs of the same trials differ in the wall time the robot stood still computing, and so in
// t_exe and t_n; without it they are the same, scenario means included. A difference on the
// robot's clock stays one.
TEST(ReadReport, WithoutWallTimesComparesTheRobotsClockWhateverTheComputeTime) {
  const auto campaign = [](double t_compute_0, double t_compute_1, double t_path_shift) {
    experiments::CampaignResult c = full_campaign();
    std::vector<experiments::TrialRecord> trials{full_trial(0, true), full_trial(1, false)};
    const double computes[] = {t_compute_0, t_compute_1};
    for (std::size_t i = 0; i < trials.size(); ++i) {
      experiments::TrialRecord& t = trials[i];
      t.times.idle += computes[i] - t.t_compute;
      t.t_compute = computes[i];
      t.times.path += t_path_shift;
      t.t_exe = t.times.total();
    }
    c.scenarios[0] = experiments::aggregate("valve", std::move(trials));
    return to_json(c);
  };
  const json a = campaign(0.125, 0.135, 0.0);
  for (const auto& [c0, c1] : {std::pair{2.718281828, 0.1}, {13.7, 0.0}, {0.0, 9.25}}) {
    const json b = campaign(c0, c1, 0.0);
    ASSERT_NE(a, b);
    // As written: a NaN (the safety margin of a trial without cycles) is null in the file.
    EXPECT_EQ(without_wall_times(a).dump(), without_wall_times(b).dump()) << c0 << " " << c1;
  }
  const json slower = campaign(0.125, 0.135, 1e-6);  // a microsecond more on the robot's clock
  EXPECT_NE(without_wall_times(a).dump(), without_wall_times(slower).dump());
  const json stripped = without_wall_times(a);
  const json& valve = stripped["scenarios"]["valve"];
  EXPECT_FALSE(valve.contains("t_compute"));
  EXPECT_FALSE(valve.contains("ratio_to_bound"));
  EXPECT_NEAR(valve["t_n"]["mean"].get<double>(), 0.3, 1e-9);
}

}  // namespace
}  // namespace maintbot::report
