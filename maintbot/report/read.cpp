#include "maintbot/report/read.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "maintbot/core/error.hpp"
#include "maintbot/experiments/record_json.hpp"

namespace maintbot::report {
namespace {

using experiments::TrialRecord;
using nlohmann::json;

void read_figures(const experiments::JsonReader& figures, experiments::CampaignResult& c) {
  for_each_object(figures, "admittance", [&](const experiments::JsonReader& a) {
    experiments::AdmittanceResponse r;
    r.F_des = a.number("F_des");
    r.settled_force = a.number("settled_force");
    r.t = a.numbers("t");
    r.force = a.numbers("force");
    r.command = a.numbers("command");
    c.admittance.push_back(std::move(r));
  });
  for_each_object(figures, "ibvs", [&](const experiments::JsonReader& i) {
    experiments::IbvsRun r;
    r.pose = i.integer<int>("pose");
    r.start_offset = vector3(i.at("start_offset"), i, "start_offset");
    r.final_error = i.number("final_error");
    r.t = i.numbers("t");
    r.error_px = i.numbers("error_px");
    for (const json& p : i.array("path")) r.path.push_back(vector3(p, i, "path"));
    for (const json& sample : i.array("features")) {
      std::vector<Eigen::Vector2d> points;
      if (!sample.is_array()) throw i.error("features", "holds a sample that is not a list");
      for (const json& uv : sample) {
        if (!uv.is_array() || uv.size() != 2 || !uv[0].is_number() || !uv[1].is_number()) {
          throw i.error("features", "holds a point that is not [u, v]");
        }
        points.emplace_back(uv[0].get<double>(), uv[1].get<double>());
      }
      r.features.push_back(std::move(points));
    }
    c.ibvs.push_back(std::move(r));
  });
}

}  // namespace

experiments::CampaignResult campaign_from_json(const json& report, const std::string& origin) {
  const experiments::JsonReader r(report, "", origin);
  experiments::CampaignResult c;
  c.profile = r.string("profile");
  c.seed = r.integer<std::uint64_t>("seed");
  c.trials_per_scenario = r.integer<int>("trials_per_scenario");
  // As `maintbot run --trials` allows: a merge sizes its table of trials by it.
  if (c.trials_per_scenario < 1 || c.trials_per_scenario > 1000) {
    throw r.error("trials_per_scenario", "is not between 1 and 1000");
  }
  c.wall_time_s = r.number("wall_time_s");
  c.machine = r.string("machine");
  read_figures(r.object("figures"), c);
  // The groups in campaign order: a shard says it; a whole report's object keys are sorted, and
  // so is the order in which it is read back.
  std::vector<experiments::TrialGroup> order;
  if (report.contains("shard")) {
    const experiments::JsonReader s = r.object("shard");
    experiments::ShardInfo info;
    info.shard = {s.integer<int>("index"), s.integer<int>("count")};
    if (info.shard.count < 1 || info.shard.index < 0 || info.shard.index >= info.shard.count) {
      throw s.error("index", fmt::format("{}/{} is not a shard (0 <= i < N)", info.shard.index,
                                         info.shard.count));
    }
    info.campaign = s.string("campaign");
    for_each_object(s, "groups", [&](const experiments::JsonReader& g) {
      info.groups.push_back({g.string("scenario"), g.string("fault")});
    });
    order = info.groups;
    c.shard = std::move(info);
  }
  const json& scenarios = r.at("scenarios");
  if (!scenarios.is_object()) throw r.error("scenarios", "is not an object");
  std::vector<experiments::ScenarioMetrics> read;
  for (const auto& [key, entry] : scenarios.items()) {
    const experiments::JsonReader m(entry, "scenarios." + key, origin);
    const std::string fault = m.string("fault");
    const std::string suffix = "/" + fault;
    const bool faulted = fault != "none";
    if (faulted && (key.size() <= suffix.size() ||
                    key.compare(key.size() - suffix.size(), suffix.size(), suffix) != 0)) {
      throw m.error("fault", fmt::format("'{}' does not match the entry's name '{}'", fault, key));
    }
    const std::string name = faulted ? key.substr(0, key.size() - suffix.size()) : key;
    std::vector<TrialRecord> trials;
    for_each_object(m, "trials", [&](const experiments::JsonReader& t) {
      trials.push_back(experiments::trial_from_json(t));
    });
    read.push_back(experiments::aggregate(name, std::move(trials)));
    read.back().fault = fault;
  }
  if (order.empty()) {
    c.scenarios = std::move(read);
    return c;
  }
  for (const experiments::TrialGroup& g : order) {
    for (experiments::ScenarioMetrics& m : read) {
      if (m.name == g.scenario && m.fault == g.fault) c.scenarios.push_back(std::move(m));
    }
  }
  if (c.scenarios.size() != read.size()) {
    throw r.error("scenarios", "holds a group that is not among shard.groups");
  }
  return c;
}

experiments::CampaignResult read_report(const std::filesystem::path& path) {
  const std::filesystem::path file = path.extension() == ".json" ? path : path / "report.json";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string(), 0, 0}, "cannot be read (no such file?)");
  json document;
  try {
    document = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError({file.string(), 0, 0},
                     fmt::format("is not JSON (at byte {}): {}", e.byte, e.what()));
  }
  return campaign_from_json(document, file.string());
}

namespace {

// A trial's time on the robot's clock: `t` less its wall-time part, to the nanosecond, so that
// (a + c1) − c1 and (a + c2) − c2 compare equal.
double robot_clock(double t, double t_compute) { return std::round((t - t_compute) * 1e9) / 1e9; }

json mean_std_of(const json& trials, const char* key) {
  std::vector<double> values;
  for (const json& t : trials) values.push_back(t.at(key).get<double>());
  const experiments::MeanStd m = experiments::mean_std(values);
  return {{"mean", m.mean}, {"std", m.std}};
}

}  // namespace

json without_wall_times(json report) {
  if (report.is_object()) {
    // A trial: t_exe and t_n hold t_compute (the one wall-time figure in them).
    if (report.contains("t_compute") && report["t_compute"].is_number()) {
      const double c = report["t_compute"].get<double>();
      for (const char* key : {"t_exe", "t_n"}) {
        if (report.contains(key) && report[key].is_number()) {
          report[key] = robot_clock(report[key].get<double>(), c);
        }
      }
    }
    for (const char* key : {"wall_time_s", "machine", "planning_time_ms", "replanning_ms",
                            "compute_ms", "localization_ms", "t_plan_ms", "query_ms",
                            "t_compute"}) {
      report.erase(key);
    }
    for (auto& [key, value] : report.items()) value = without_wall_times(std::move(value));
    // A scenario: its t_exe and t_n over the trials as they are now, and no ratio made of them.
    if (report.contains("trials") && report["trials"].is_array() && report.contains("t_exe") &&
        report["t_exe"].is_object()) {
      for (const char* key : {"t_exe", "t_n"}) report[key] = mean_std_of(report["trials"], key);
      report.erase("ratio_to_bound");
    }
  } else if (report.is_array()) {
    for (json& value : report) value = without_wall_times(std::move(value));
  }
  return report;
}

}  // namespace maintbot::report
