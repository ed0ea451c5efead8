// Everything a campaign measured: the Table II metrics per scenario and the data behind the
// paper's figures 7 (admittance force response) and 8 (IBVS accuracy). The report module turns
// it into report.json and report.html.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/experiments/metrics.hpp"

namespace maintbot::experiments {

// Fig. 7: one force-controlled coordinate (tool z) pressing on a stiff surface.
struct AdmittanceResponse {
  double F_des = 0.0;               // N
  std::vector<double> t;            // s
  std::vector<double> force;        // N, measured F_act along tool z
  std::vector<double> command;      // m/s, controller output u_A along tool z
  double settled_force = 0.0;       // N, mean over the last second
};

// Fig. 8: IBVS from one start pose to the goal.
struct IbvsRun {
  int pose = 0;                              // 1..4 as in the paper's Fig. 6
  Vector3 start_offset = Vector3::Zero();    // m, start pose relative to the goal
  std::vector<double> t;                     // s
  std::vector<Vector3> path;                 // m, camera position relative to the goal
  std::vector<std::vector<Eigen::Vector2d>> features;  // px, per sample, per point
  std::vector<double> error_px;              // mean feature error per sample
  double final_error = 0.0;                  // m, Cartesian distance to the goal at the end
};

// A slice of a campaign (issue 23): the trials whose position in the campaign's job order
// (group-major, then trial index) is congruent to `index` modulo `count`.
struct Shard {
  int index = 0;  // from 0
  int count = 1;
  [[nodiscard]] bool holds(int job) const { return job % count == index; }
};

// The trials of one scenario under one fault class (a row of Table II or of the fault campaign).
struct TrialGroup {
  std::string scenario;
  std::string fault = "none";
  bool operator==(const TrialGroup&) const = default;
};

// What a shard's result carries so that a merge can check that its shards are of one campaign
// and that every trial is there.
struct ShardInfo {
  Shard shard;
  std::vector<TrialGroup> groups;  // every group of the campaign, in its order
  std::string campaign;            // the campaign's options, canonical (campaign_signature)
};

struct CampaignResult {
  std::string profile;
  std::uint64_t seed = 0;
  int trials_per_scenario = 0;
  double wall_time_s = 0.0;
  std::string machine;  // CPU model and cores, for the figures
  std::vector<ScenarioMetrics> scenarios;
  std::vector<AdmittanceResponse> admittance;
  std::vector<IbvsRun> ibvs;
  // Set on one shard's result; its `scenarios` then hold only the groups it ran trials of, and
  // only those trials. The figures above are measured by shard 0 alone.
  std::optional<ShardInfo> shard;
};

}  // namespace maintbot::experiments
