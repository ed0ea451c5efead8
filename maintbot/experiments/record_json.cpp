#include "maintbot/experiments/record_json.hpp"

namespace maintbot::experiments {

using nlohmann::json;

json trial_to_json(const TrialRecord& t) {
  json events = json::array();
  for (const auto& e : t.events) {
    events.push_back({{"component", e.component},
                      {"cause", e.cause},
                      {"signal", e.signal},
                      {"detail", e.detail},
                      {"recovery", e.recovery},
                      {"t", e.t}});
  }
  json faults = json::array();
  for (const auto& f : t.faults) {
    faults.push_back({{"fault", f.fault},
                      {"expected_class", f.expected_class},
                      {"target", f.target},
                      {"injected", f.injected},
                      {"t_injected", f.t_injected},
                      {"detected", f.detected},
                      {"detected_by", f.detected_by},
                      {"t_detected", f.t_detected},
                      {"cause", f.cause},
                      {"recovery", f.recovery},
                      {"outcome", f.outcome},
                      {"explanation", f.explanation}});
  }
  const auto& sr = t.safety;
  const json safety = {{"cycles", sr.cycles},
                       {"violations",
                        {{"contact_force", sr.contact_force},
                         {"joint_position", sr.joint_position},
                         {"joint_velocity", sr.joint_velocity},
                         {"non_finite_command", sr.non_finite_command},
                         {"stale_not_stopped", sr.stale_not_stopped}}},
                       {"peak_contact_force", sr.peak_contact_force},
                       {"max_velocity_ratio", sr.max_velocity_ratio},
                       {"min_position_margin", sr.min_position_margin},
                       {"stale_episodes", sr.stale_episodes},
                       {"longest_stop_s", sr.longest_stop_s},
                       {"first_violation", sr.first_violation}};
  json final_state = json::array();
  for (const auto& c : t.final_state) {
    json check = {{"component", c.component},
                  {"position_error", c.position_error},
                  {"angle_error", c.angle_error},
                  {"within_tolerance", c.within_tolerance}};
    if (c.fastened) check["fastened"] = *c.fastened;
    final_state.push_back(std::move(check));
  }
  json components = json::array();
  for (const auto& c : t.perception.components) {
    components.push_back({{"component", c.component},
                          {"status", c.status},
                          {"in_world", c.in_world},
                          {"position_error", c.position_error},
                          {"angle_error", c.angle_error}});
  }
  json looks = json::array();
  for (const LookRecord& l : t.perception.looks) {
    looks.push_back({{"t", l.t},
                     {"component", l.component},
                     {"reason", l.reason},
                     {"frames", l.frames},
                     {"motion_time_s", l.motion_time_s},
                     {"compute_ms", l.compute_ms},
                     {"status", l.status},
                     {"inlier_fraction", l.inlier_fraction}});
  }
  const json perception = {{"method", t.perception.method},
                           {"frames", t.perception.frames},
                           {"coverage", t.perception.coverage},
                           {"motion_time_s", t.perception.motion_time_s},
                           {"compute_ms", t.perception.compute_ms},
                           {"localization_ms", t.perception.localization_ms},
                           {"max_position_error", t.perception.max_position_error},
                           {"max_angle_error", t.perception.max_angle_error},
                           {"components", components},
                           {"looks", looks}};
  const json paths = {{"method", t.paths.method},
                      {"queries", t.paths.queries},
                      {"failures", t.paths.failures},
                      {"t_plan_ms", t.paths.t_plan_ms},
                      {"query_ms", t.paths.query_ms}};
  return {{"index", t.index},
          {"seed", t.seed},
          {"success", t.success},
          {"failure_cause", t.failure_cause},
          {"reason", t.reason},
          {"t_exe", t.t_exe},
          {"t_path", t.times.path},
          {"t_vsc", t.times.vsc},
          {"t_ftc", t.times.ftc},
          {"t_n", t.times.idle},
          {"t_compute", t.t_compute},
          {"t_lower_bound", t.lower_bound.t},
          {"lower_bound",
           {{"t_path", t.lower_bound.times.path},
            {"t_vsc", t.lower_bound.times.vsc},
            {"t_ftc", t.lower_bound.times.ftc},
            {"t_n", t.lower_bound.times.idle},
            {"survey_s", t.lower_bound.survey_s},
            {"ik_misses", t.lower_bound.ik_misses}}},
          {"mp_count", t.mp_count},
          {"ap_count", t.ap_count},
          {"planning_time_ms", t.planning_time_ms},
          {"replanning_ms", t.replanning_ms},
          {"wall_time_s", t.wall_time_s},
          {"variant", t.variant},
          {"plan", t.plan},
          {"perception", perception},
          {"paths", paths},
          {"events", events},
          {"final_state", final_state},
          {"faults", faults},
          {"safety", safety},
          {"ft_spikes_rejected", t.ft_spikes_rejected},
          {"not_removed", t.not_removed}};
}

TrialRecord trial_from_json(const JsonReader& r) {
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
  t.t_compute = r.number("t_compute");
  t.lower_bound.t = r.number("t_lower_bound");
  const JsonReader b = r.object("lower_bound");
  t.lower_bound.times.path = b.number("t_path");
  t.lower_bound.times.vsc = b.number("t_vsc");
  t.lower_bound.times.ftc = b.number("t_ftc");
  t.lower_bound.times.idle = b.number("t_n");
  t.lower_bound.survey_s = b.number("survey_s");
  t.lower_bound.ik_misses = b.integer<int>("ik_misses");
  t.mp_count = r.integer<int>("mp_count");
  t.ap_count = r.integer<int>("ap_count");
  t.planning_time_ms = r.number("planning_time_ms");
  t.replanning_ms = r.number("replanning_ms");
  t.wall_time_s = r.number("wall_time_s");
  t.variant = r.string("variant");
  t.plan = r.strings("plan");
  const JsonReader p = r.object("perception");
  t.perception.method = p.string("method");
  t.perception.frames = p.integer<int>("frames");
  t.perception.coverage = p.number("coverage");
  t.perception.motion_time_s = p.number("motion_time_s");
  t.perception.compute_ms = p.number("compute_ms");
  t.perception.localization_ms = p.number("localization_ms");
  t.perception.max_position_error = p.number("max_position_error");
  t.perception.max_angle_error = p.number("max_angle_error");
  for_each_object(p, "components", [&](const JsonReader& c) {
    t.perception.components.push_back({c.string("component"), c.string("status"),
                                       c.boolean("in_world"), c.number("position_error"),
                                       c.number("angle_error")});
  });
  for_each_object(p, "looks", [&](const JsonReader& l) {
    t.perception.looks.push_back({l.number("t"), l.string("component"), l.string("reason"),
                                  l.integer<int>("frames"), l.number("motion_time_s"),
                                  l.number("compute_ms"), l.string("status"),
                                  l.number("inlier_fraction")});
  });
  const JsonReader paths = r.object("paths");
  t.paths.method = paths.string("method");
  t.paths.queries = paths.integer<int>("queries");
  t.paths.failures = paths.integer<int>("failures");
  t.paths.t_plan_ms = paths.number("t_plan_ms");
  t.paths.query_ms = paths.numbers("query_ms");
  for_each_object(r, "events", [&](const JsonReader& e) {
    t.events.push_back({e.string("component"), e.string("cause"), e.string("signal"),
                        e.string("detail"), e.string("recovery"), e.number("t")});
  });
  for_each_object(r, "final_state", [&](const JsonReader& c) {
    t.final_state.push_back({c.string("component"), c.number("position_error"),
                             c.number("angle_error"), c.boolean("within_tolerance"),
                             c.optional_boolean("fastened")});
  });
  for_each_object(r, "faults", [&](const JsonReader& f) {
    FaultRecord fault;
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
  const JsonReader s = r.object("safety");
  t.safety.cycles = s.integer<std::int64_t>("cycles");
  const JsonReader v = s.object("violations");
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

TrialRecord trial_from_json(const json& trial, const std::string& origin) {
  return trial_from_json(JsonReader(trial, "trial", origin));
}

}  // namespace maintbot::experiments
