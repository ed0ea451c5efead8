#include "maintbot/report/read.hpp"

#include <fmt/format.h>

#include <fstream>
#include <limits>

#include "maintbot/core/error.hpp"

namespace maintbot::report {
namespace {

using experiments::TrialRecord;
using nlohmann::json;

// Reads the members of one JSON object, naming the path of what is missing or wrong.
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& origin)
      : j_(j), path_(std::move(path)), origin_(origin) {
    if (!j_.is_object()) throw error("", "is not an object");
  }

  [[nodiscard]] const json& at(const char* key) const {
    if (!j_.contains(key)) throw error(key, "is missing");
    return j_[key];
  }
  // A number; null is NaN (what nlohmann writes for a NaN or an infinity).
  [[nodiscard]] double number(const char* key) const {
    const json& v = at(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) throw error(key, "is not a number");
    return v.get<double>();
  }
  template <class Int>
  [[nodiscard]] Int integer(const char* key) const {
    const json& v = at(key);
    if (!v.is_number_integer()) throw error(key, "is not an integer");
    return v.get<Int>();
  }
  [[nodiscard]] bool boolean(const char* key) const {
    const json& v = at(key);
    if (!v.is_boolean()) throw error(key, "is not true or false");
    return v.get<bool>();
  }
  [[nodiscard]] std::string string(const char* key) const {
    const json& v = at(key);
    if (!v.is_string()) throw error(key, "is not a string");
    return v.get<std::string>();
  }
  [[nodiscard]] const json& array(const char* key) const {
    const json& v = at(key);
    if (!v.is_array()) throw error(key, "is not a list");
    return v;
  }
  [[nodiscard]] std::vector<double> numbers(const char* key) const {
    std::vector<double> out;
    for (const json& v : array(key)) {
      if (v.is_null()) {
        out.push_back(std::numeric_limits<double>::quiet_NaN());
      } else if (v.is_number()) {
        out.push_back(v.get<double>());
      } else {
        throw error(key, "holds something that is not a number");
      }
    }
    return out;
  }
  [[nodiscard]] std::vector<std::string> strings(const char* key) const {
    std::vector<std::string> out;
    for (const json& v : array(key)) {
      if (!v.is_string()) throw error(key, "holds something that is not a string");
      out.push_back(v.get<std::string>());
    }
    return out;
  }
  // The object at `key` (or at element `index` of the list at `key`).
  [[nodiscard]] Reader object(const char* key) const { return {at(key), child(key), origin_}; }
  [[nodiscard]] std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[nodiscard]] const std::string& origin() const { return origin_; }

  [[nodiscard]] InputError error(const std::string& key, const std::string& what) const {
    const std::string where = key.empty() ? (path_.empty() ? "the report" : path_) : child(key);
    return InputError({origin_, 0, 0}, fmt::format("{} {}", where, what));
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& origin_;
};

// Calls `read` with a Reader on every element of the list at `key`.
template <class Read>
void for_each_object(const Reader& r, const char* key, Read read) {
  const json& list = r.array(key);
  for (std::size_t i = 0; i < list.size(); ++i) {
    read(Reader(list[i], fmt::format("{}[{}]", r.child(key), i), r.origin()));
  }
}

Vector3 vector3(const json& v, const Reader& r, const char* key) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    throw r.error(key, "holds something that is not [x, y, z]");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

TrialRecord read_trial(const Reader& r) {
  TrialRecord t;
  t.index = r.integer<int>("index");
  t.seed = r.integer<std::uint64_t>("seed");
  t.success = r.boolean("success");
  t.failure_cause = r.string("failure_cause");
  t.reason = r.string("reason");
  t.t_exe = r.number("t_exe");
  t.times.path = r.number("t_path");
  t.times.vsc = r.number("t_vsc");
  t.times.ftc = r.number("t_ftc");
  t.times.idle = r.number("t_n");
  t.mp_count = r.integer<int>("mp_count");
  t.ap_count = r.integer<int>("ap_count");
  t.planning_time_ms = r.number("planning_time_ms");
  t.wall_time_s = r.number("wall_time_s");
  t.variant = r.string("variant");
  t.plan = r.strings("plan");
  const Reader p = r.object("perception");
  t.perception.method = p.string("method");
  t.perception.frames = p.integer<int>("frames");
  t.perception.coverage = p.number("coverage");
  t.perception.motion_time_s = p.number("motion_time_s");
  t.perception.compute_ms = p.number("compute_ms");
  t.perception.localization_ms = p.number("localization_ms");
  t.perception.max_position_error = p.number("max_position_error");
  t.perception.max_angle_error = p.number("max_angle_error");
  for_each_object(p, "components", [&](const Reader& c) {
    t.perception.components.push_back({c.string("component"), c.string("status"),
                                       c.boolean("in_world"), c.number("position_error"),
                                       c.number("angle_error")});
  });
  const Reader paths = r.object("paths");
  t.paths.method = paths.string("method");
  t.paths.queries = paths.integer<int>("queries");
  t.paths.failures = paths.integer<int>("failures");
  t.paths.t_plan_ms = paths.number("t_plan_ms");
  t.paths.query_ms = paths.numbers("query_ms");
  for_each_object(r, "events", [&](const Reader& e) {
    t.events.push_back({e.string("component"), e.string("cause"), e.string("signal"),
                        e.string("detail"), e.string("recovery"), e.number("t")});
  });
  for_each_object(r, "final_state", [&](const Reader& c) {
    t.final_state.push_back({c.string("component"), c.number("position_error"),
                             c.number("angle_error"), c.boolean("within_tolerance")});
  });
  for_each_object(r, "faults", [&](const Reader& f) {
    experiments::FaultRecord fault;
    fault.fault = f.string("fault");
    fault.expected_class = f.string("expected_class");
    fault.target = f.string("target");
    fault.injected = f.string("injected");
    fault.t_injected = f.number("t_injected");
    fault.detected = f.boolean("detected");
    fault.detected_by = f.string("detected_by");
    fault.t_detected = f.number("t_detected");
    fault.cause = f.string("cause");
    fault.recovery = f.string("recovery");
    fault.outcome = f.string("outcome");
    fault.explanation = f.string("explanation");
    t.faults.push_back(std::move(fault));
  });
  const Reader s = r.object("safety");
  t.safety.cycles = s.integer<std::int64_t>("cycles");
  const Reader v = s.object("violations");
  t.safety.contact_force = v.integer<std::int64_t>("contact_force");
  t.safety.joint_position = v.integer<std::int64_t>("joint_position");
  t.safety.joint_velocity = v.integer<std::int64_t>("joint_velocity");
  t.safety.non_finite_command = v.integer<std::int64_t>("non_finite_command");
  t.safety.stale_not_stopped = v.integer<std::int64_t>("stale_not_stopped");
  t.safety.peak_contact_force = s.number("peak_contact_force");
  t.safety.max_velocity_ratio = s.number("max_velocity_ratio");
  t.safety.min_position_margin = s.number("min_position_margin");
  t.safety.stale_episodes = s.integer<int>("stale_episodes");
  t.safety.longest_stop_s = s.number("longest_stop_s");
  t.safety.first_violation = s.string("first_violation");
  t.ft_spikes_rejected = r.integer<std::int64_t>("ft_spikes_rejected");
  t.not_removed = r.strings("not_removed");
  return t;
}

void read_figures(const Reader& figures, experiments::CampaignResult& c) {
  for_each_object(figures, "admittance", [&](const Reader& a) {
    experiments::AdmittanceResponse r;
    r.F_des = a.number("F_des");
    r.settled_force = a.number("settled_force");
    r.t = a.numbers("t");
    r.force = a.numbers("force");
    r.command = a.numbers("command");
    c.admittance.push_back(std::move(r));
  });
  for_each_object(figures, "ibvs", [&](const Reader& i) {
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

TrialRecord trial_from_json(const json& trial, const std::string& origin) {
  return read_trial(Reader(trial, "trial", origin));
}

experiments::CampaignResult campaign_from_json(const json& report, const std::string& origin) {
  const Reader r(report, "", origin);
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
    const Reader s = r.object("shard");
    experiments::ShardInfo info;
    info.shard = {s.integer<int>("index"), s.integer<int>("count")};
    if (info.shard.count < 1 || info.shard.index < 0 || info.shard.index >= info.shard.count) {
      throw s.error("index", fmt::format("{}/{} is not a shard (0 <= i < N)", info.shard.index,
                                         info.shard.count));
    }
    info.campaign = s.string("campaign");
    for_each_object(s, "groups", [&](const Reader& g) {
      info.groups.push_back({g.string("scenario"), g.string("fault")});
    });
    order = info.groups;
    c.shard = std::move(info);
  }
  const json& scenarios = r.at("scenarios");
  if (!scenarios.is_object()) throw r.error("scenarios", "is not an object");
  std::vector<experiments::ScenarioMetrics> read;
  for (const auto& [key, entry] : scenarios.items()) {
    const Reader m(entry, "scenarios." + key, origin);
    const std::string fault = m.string("fault");
    const std::string suffix = "/" + fault;
    const bool faulted = fault != "none";
    if (faulted && (key.size() <= suffix.size() ||
                    key.compare(key.size() - suffix.size(), suffix.size(), suffix) != 0)) {
      throw m.error("fault", fmt::format("'{}' does not match the entry's name '{}'", fault, key));
    }
    const std::string name = faulted ? key.substr(0, key.size() - suffix.size()) : key;
    std::vector<TrialRecord> trials;
    for_each_object(m, "trials", [&](const Reader& t) { trials.push_back(read_trial(t)); });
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

json without_wall_times(json report) {
  if (report.is_object()) {
    for (const char* key : {"wall_time_s", "machine", "planning_time_ms", "compute_ms",
                            "localization_ms", "t_plan_ms", "query_ms", "t_compute"}) {
      report.erase(key);
    }
    for (auto& [key, value] : report.items()) value = without_wall_times(std::move(value));
  } else if (report.is_array()) {
    for (json& value : report) value = without_wall_times(std::move(value));
  }
  return report;
}

}  // namespace maintbot::report
