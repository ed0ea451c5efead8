#include "maintbot/report/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "maintbot/core/error.hpp"
#include "maintbot/experiments/record_json.hpp"
#include "maintbot/experiments/shard.hpp"
#include "maintbot/report/replay.hpp"
#include "maintbot/report/svg.hpp"

namespace maintbot::report {
namespace {

using experiments::CampaignResult;
using experiments::MeanStd;
using experiments::ScenarioMetrics;
using experiments::TrialRecord;
using nlohmann::json;

json ms(const MeanStd& v) { return {{"mean", v.mean}, {"std", v.std}}; }

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

constexpr const char* kStyle = R"(
body{font-family:sans-serif;max-width:1180px;margin:24px auto;color:#222;line-height:1.4}
h1{font-size:24px}h2{font-size:19px;margin-top:32px;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:8px 0;font-size:13px}
td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}
.paper{color:#777}.ok{color:#1a7f37}.bad{color:#b3261e}
.grid{display:flex;flex-wrap:wrap;gap:12px}
.note{color:#555;font-size:13px}
)";

std::string table_ii(const CampaignResult& c) {
  std::string h =
      "<table><tr><th class=l>application</th><th></th><th>t_exe [s]</th><th>t_path</th>"
      "<th>t_vsc</th><th>t_ftc</th><th>t_n</th>"
      "<th title=\"wall time of perception and planning, the robot standing still: inside t_n"
      "\">of it t_compute</th><th>σ_exe</th><th>|MP|</th><th>S</th>"
      "<th>planning / s&amp;c / device failures</th>"
      "<th title=\"the least time the arm and the cell allow for the task's program\">t_lower_bound"
      "</th><th>t_exe / bound</th></tr>\n";
  for (const ScenarioMetrics& m : c.scenarios) {
    if (m.fault != "none") continue;  // the fault campaign has its own table
    const double bound = m.t_lower_bound.mean;
    const auto ratio = [bound](double t) {
      return bound > 0.0 ? fmt::format("{:.2f}×", t / bound) : std::string("—");
    };
    h += fmt::format(
        "<tr><td class=l rowspan=2>{}</td><td class=l>maintbot</td><td>{:.1f}</td><td>{:.1f}</td>"
        "<td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.2f}</td><td>{}</td>"
        "<td class={}>{:.2f}</td><td>{} / {} / {}</td><td rowspan=2>{}</td><td>{}</td></tr>\n",
        esc(m.name), m.t_exe.mean, m.t_path.mean, m.t_vsc.mean, m.t_ftc.mean, m.t_n.mean,
        m.t_compute.mean, m.t_exe.std, m.mp_count, m.success_rate >= 0.95 ? "ok" : "bad",
        m.success_rate,
        m.failures_planning, m.failures_sense_and_control, m.failures_device,
        bound > 0.0 ? fmt::format("{:.1f}", bound) : "—", ratio(m.t_exe.mean));
    if (const auto* p = experiments::paper_row(m.name)) {
      h += fmt::format(
          "<tr class=paper><td class=l>paper</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td>"
          "<td>{:.1f}</td><td>{:.1f}</td><td>—</td><td>{:.2f}</td><td>{}</td><td>{:.2f}</td>"
          "<td></td><td>{}</td></tr>\n",
          p->t_exe, p->t_path, p->t_vsc, p->t_ftc, p->t_n, p->sigma_exe, p->mp_count,
          p->success_rate, ratio(p->t_exe));
    } else {
      h += "<tr class=paper><td class=l>paper</td><td colspan=10>—</td><td></td></tr>\n";
    }
  }
  return h + "</table>\n";
}

std::string mode_charts(const CampaignResult& c) {
  std::vector<BarGroup> ours, paper;
  for (const ScenarioMetrics& m : c.scenarios) {
    ours.push_back({m.name, {m.t_path.mean, m.t_vsc.mean, m.t_ftc.mean, m.t_n.mean}});
    if (const auto* p = experiments::paper_row(m.name)) {
      paper.push_back({m.name, {p->t_path, p->t_vsc, p->t_ftc, p->t_n}});
    }
  }
  const std::vector<std::string> labels{"t_path (pos)", "t_vsc (vision)", "t_ftc (force)",
                                        "t_n (no motion)"};
  return "<div class=grid>" +
         stacked_bar_chart(ours, labels, {"maintbot: mean time by control mode", "", "s"}) +
         stacked_bar_chart(paper, labels, {"paper (Table II)", "", "s"}) + "</div>\n";
}

std::string admittance_charts(const CampaignResult& c) {
  if (c.admittance.empty()) return "<p class=note>No admittance experiment in this run.</p>\n";
  std::vector<LineSeries> force, command;
  for (const auto& r : c.admittance) {
    force.push_back({fmt::format("F_des = {:.0f} N", r.F_des), r.t, r.force});
    command.push_back({fmt::format("F_des = {:.0f} N", r.F_des), r.t, r.command});
  }
  for (const auto& r : c.admittance) {
    force.push_back({"", {r.t.front(), r.t.back()}, {r.F_des, r.F_des}, true});
  }
  std::string rows;
  for (const auto& r : c.admittance) {
    rows += fmt::format("<tr><td>{:.0f}</td><td>{:.2f}</td><td>{:.2f} %</td></tr>", r.F_des,
                        r.settled_force, 100.0 * (r.settled_force - r.F_des) / r.F_des);
  }
  return "<div class=grid>" +
         line_chart(command, {"controller output u_A (tool z)", "t [s]", "m/s"}) +
         line_chart(force, {"actual and desired force", "t [s]", "N"}) + "</div>\n" +
         "<table><tr><th>F_des [N]</th><th>settled force [N]</th><th>error</th></tr>" + rows +
         "</table>\n";
}

std::string ibvs_charts(const CampaignResult& c) {
  if (c.ibvs.empty()) return "<p class=note>No visual-servoing experiment in this run.</p>\n";
  std::vector<LineSeries> paths_xy, paths_xz, error;
  std::string rows;
  double sum = 0.0;
  for (const auto& r : c.ibvs) {
    LineSeries xy{fmt::format("pose {}", r.pose), {}, {}}, xz = xy;
    for (const Vector3& p : r.path) {
      xy.x.push_back(p.x());
      xy.y.push_back(p.y());
      xz.x.push_back(p.x());
      xz.y.push_back(p.z());
    }
    paths_xy.push_back(xy);
    paths_xz.push_back(xz);
    error.push_back({fmt::format("pose {}", r.pose), r.t, r.error_px});
    rows += fmt::format("<tr><td>{}</td><td>({:.3f}, {:.3f}, {:.3f})</td><td>{:.2f}</td></tr>",
                        r.pose, r.start_offset.x(), r.start_offset.y(), r.start_offset.z(),
                        r.final_error * 1e3);
    sum += r.final_error;
  }
  // The image-plane trajectory of the last pose (the paper shows pose four).
  const auto& last = c.ibvs.back();
  std::vector<LineSeries> uv;
  if (!last.features.empty()) {
    for (std::size_t k = 0; k < last.features.front().size(); ++k) {
      LineSeries s{fmt::format("point {}", k + 1), {}, {}};
      for (const auto& sample : last.features) {
        if (k < sample.size()) {
          s.x.push_back(sample[k].x());
          s.y.push_back(sample[k].y());
        }
      }
      uv.push_back(s);
    }
  }
  ChartOptions plane{"Cartesian paths (x-y, relative to the goal)", "x [m]", "y [m]"};
  plane.equal_aspect = true;
  ChartOptions side{"Cartesian paths (x-z)", "x [m]", "z [m]"};
  side.equal_aspect = true;
  ChartOptions image{fmt::format("u-v trajectory, pose {}", last.pose), "u [px]", "v [px]"};
  image.y_down = true;
  return "<div class=grid>" + line_chart(paths_xy, plane) + line_chart(paths_xz, side) +
         line_chart(uv, image) + line_chart(error, {"mean feature error", "t [s]", "px"}) +
         "</div>\n" +
         "<table><tr><th>pose</th><th>start offset [m]</th><th>final error [mm]</th></tr>" + rows +
         fmt::format("<tr><td>mean</td><td></td><td>{:.2f} (paper: 1.2)</td></tr></table>\n",
                     1e3 * sum / c.ibvs.size());
}

std::string fault_cell(const TrialRecord& t) {
  std::string h;
  for (const auto& f : t.faults) {
    h += fmt::format("<b>{}</b>{}: {}", esc(f.fault),
                     f.target.empty() ? "" : " on " + esc(f.target), esc(f.injected));
    if (f.t_injected >= 0) h += fmt::format(" (at {:.1f} s)", f.t_injected);
    if (f.detected) {
      h += fmt::format("; detected at {:.1f} s by {} ({})", f.t_detected, esc(f.detected_by),
                       esc(f.cause));
    }
    if (!f.recovery.empty()) h += "; recovery: " + esc(f.recovery);
    h += fmt::format("; <span class={}>{}</span>", f.outcome == "failed" ? "bad" : "ok",
                     esc(f.outcome));
    if (!f.explanation.empty()) h += ": " + esc(f.explanation);
    h += "<br>";
  }
  return h;
}

std::string safety_cell(const TrialRecord& t) {
  const auto& s = t.safety;
  return fmt::format(
      "<span class={}>{} violation(s)</span> in {} cycles; peak contact {:.1f} N, max |q̇|/limit "
      "{:.2f}, joint margin {:.3f} rad, {} stale episode(s){}{}",
      s.violations() == 0 ? "ok" : "bad", s.violations(), s.cycles, s.peak_contact_force,
      s.max_velocity_ratio, s.min_position_margin, s.stale_episodes,
      s.stale_episodes > 0 ? fmt::format(" (at rest after {:.2f} s)", s.longest_stop_s) : "",
      s.first_violation.empty() ? "" : "; first: " + esc(s.first_violation));
}

std::string fault_table(const CampaignResult& c) {
  const std::vector<experiments::FaultSummary> rows = experiments::summarize_faults(c.scenarios);
  if (rows.empty()) return "<p class=note>No faults injected in this run.</p>\n";
  std::string h =
      "<table><tr><th class=l>scenario</th><th class=l>fault</th><th class=l>class</th>"
      "<th>trials</th><th>S</th><th>S fault-free</th><th>paper S</th><th>handled</th>"
      "<th>recovered</th><th>tolerated</th><th>explained failures</th><th>failed</th>"
      "<th>not triggered / n.a.</th><th>detected</th><th>mean detection latency [s]</th>"
      "<th>safety violations</th></tr>\n";
  for (const auto& f : rows) {
    h += fmt::format(
        "<tr><td class=l>{}</td><td class=l>{}</td><td class=l>{}</td><td>{}</td>"
        "<td class={}>{:.2f}</td><td>{}</td><td>0.80</td><td>{:.2f}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td><td>{} / {}</td><td>{}</td><td>{:.2f}</td><td class={}>{}</td>"
        "</tr>\n",
        esc(f.scenario), esc(f.fault), esc(f.expected_class), f.trials,
        f.success_rate >= 0.95 ? "ok" : "bad", f.success_rate,
        f.baseline_success_rate < 0 ? "—" : fmt::format("{:.2f}", f.baseline_success_rate),
        f.handled_rate(), f.recovered, f.tolerated, f.explained_failures, f.failed, f.not_triggered,
        f.not_applicable, f.detected, f.mean_detection_latency_s,
        f.safety_violations == 0 ? "ok" : "bad", f.safety_violations);
  }
  return h + "</table>\n";
}

// The run's re-localizations (issue 17): when, why, how many frames and what was found.
std::string looks_cell(const TrialRecord& t) {
  std::string h;
  for (const experiments::LookRecord& l : t.perception.looks) {
    h += fmt::format("{:.1f} s {} ({}): {} frames, {:.1f} s, {:.0f} ms, {} ({:.0f} %)<br>", l.t,
                     esc(l.component), esc(l.reason), l.frames, l.motion_time_s, l.compute_ms,
                     esc(l.status), 100.0 * l.inlier_fraction);
  }
  return h.empty() ? "—" : h;
}

std::string trials_table(const ScenarioMetrics& m) {
  std::string h = fmt::format(
      "<h3>{}</h3><table><tr><th>trial</th><th>seed</th><th>result</th><th>t_exe</th>"
      "<th>t_path</th><th>t_vsc</th><th>t_ftc</th><th>t_n</th><th>of it t_compute</th>"
      "<th>APs</th><th>worst final "
      "error [mm]</th><th>perception: frames, ms, worst error [mm / °]</th>"
      "<th>looks: reason, frames, status</th><th>path queries, t_plan [ms]</th>"
      "<th class=l>events</th><th class=l>faults</th>"
      "<th class=l>safety</th></tr>\n",
      m.fault == "none" ? esc(m.name) : esc(m.name) + " with " + esc(m.fault));
  for (const TrialRecord& t : m.trials) {
    double worst = 0.0;
    for (const auto& c : t.final_state) worst = std::max(worst, c.position_error);
    std::string events;
    for (const auto& e : t.events) {
      events += fmt::format("{:.1f} s {} {} ({}): {}; {}<br>", e.t, esc(e.component), e.cause,
                            e.signal, esc(e.detail), esc(e.recovery));
    }
    h += fmt::format(
        "<tr><td><a href=\"#replay={}\" title=\"replay this trial\">{} ▶</a></td><td>{}</td>"
        "<td class={}>{}</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}"
        "</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td><td>{}</td><td>{:.2f}</td><td>{}</td>"
        "<td class=l>{}</td><td>{}</td><td class=l>{}</td><td class=l>{}</td><td class=l>{}</td>"
        "</tr>\n",
        esc(experiments::trial_file_stem({m.name, m.fault}, t.index)), t.index, t.seed,
        t.success ? "ok" : "bad", t.success ? "success" : esc(t.reason), t.t_exe, t.times.path,
        t.times.vsc, t.times.ftc, t.times.idle, t.t_compute, t.ap_count, worst * 1e3,
        fmt::format("{} {}, {:.0f}, {:.2f} / {:.2f}", esc(t.perception.method), t.perception.frames,
                    t.perception.compute_ms, 1e3 * t.perception.max_position_error,
                    t.perception.max_angle_error * 180.0 / M_PI),
        looks_cell(t),
        fmt::format("{} {} ({} failed), {:.1f}", esc(t.paths.method), t.paths.queries,
                    t.paths.failures, t.paths.t_plan_ms),
        (t.variant.empty() ? "" : "variant: " + esc(t.variant) + "<br>") + events, fault_cell(t),
        safety_cell(t));
  }
  return h + "</table>\n";
}

// t / bound, or null without a bound.
json ratio_to(double t, double bound) { return bound > 0.0 ? json(t / bound) : json(nullptr); }

}  // namespace

json to_json(const CampaignResult& c) {
  json scenarios = json::object();
  for (const ScenarioMetrics& m : c.scenarios) {
    json trials = json::array();
    for (const TrialRecord& t : m.trials) trials.push_back(experiments::trial_to_json(t));
    json entry = {{"fault", m.fault},
                  {"t_exe", ms(m.t_exe)},
                  {"t_path", ms(m.t_path)},
                  {"t_vsc", ms(m.t_vsc)},
                  {"t_ftc", ms(m.t_ftc)},
                  {"t_n", ms(m.t_n)},
                  {"t_compute", ms(m.t_compute)},
                  {"t_lower_bound", ms(m.t_lower_bound)},
                  {"ratio_to_bound", ratio_to(m.t_exe.mean, m.t_lower_bound.mean)},
                  {"mp_count", m.mp_count},
                  {"success_rate", m.success_rate},
                  {"failures",
                   {{"planning", m.failures_planning},
                    {"sense_and_control", m.failures_sense_and_control},
                    {"device", m.failures_device}}},
                  {"trials", trials}};
    if (const auto* p = experiments::paper_row(m.name)) {
      entry["paper"] = {{"t_exe", p->t_exe},
                        {"t_path", p->t_path},
                        {"t_vsc", p->t_vsc},
                        {"t_ftc", p->t_ftc},
                        {"t_n", p->t_n},
                        {"sigma_exe", p->sigma_exe},
                        {"mp_count", p->mp_count},
                        {"success_rate", p->success_rate},
                        {"ratio_to_bound", ratio_to(p->t_exe, m.t_lower_bound.mean)}};
    }
    scenarios[m.fault == "none" ? m.name : m.name + "/" + m.fault] = entry;
  }
  json fault_campaign = json::array();
  for (const experiments::FaultSummary& f : experiments::summarize_faults(c.scenarios)) {
    fault_campaign.push_back(
        {{"scenario", f.scenario},
         {"fault", f.fault},
         {"expected_class", f.expected_class},
         {"trials", f.trials},
         {"success_rate", f.success_rate},
         {"baseline_success_rate",
          f.baseline_success_rate < 0.0 ? json(nullptr) : json(f.baseline_success_rate)},
         {"handled_rate", f.handled_rate()},
         {"recovered", f.recovered},
         {"tolerated", f.tolerated},
         {"explained_failures", f.explained_failures},
         {"failed", f.failed},
         {"not_triggered", f.not_triggered},
         {"not_applicable", f.not_applicable},
         {"detected", f.detected},
         {"mean_detection_latency_s", f.mean_detection_latency_s},
         {"safety_violations", f.safety_violations},
         {"paper_success_rate", 0.8}});
  }
  json admittance = json::array();
  for (const auto& r : c.admittance) {
    admittance.push_back({{"F_des", r.F_des},
                          {"settled_force", r.settled_force},
                          {"t", r.t},
                          {"force", r.force},
                          {"command", r.command}});
  }
  json ibvs = json::array();
  for (const auto& r : c.ibvs) {
    json path = json::array();
    for (const Vector3& p : r.path) path.push_back({p.x(), p.y(), p.z()});
    json features = json::array();
    for (const auto& sample : r.features) {
      json points = json::array();
      for (const Eigen::Vector2d& uv : sample) points.push_back({uv.x(), uv.y()});
      features.push_back(std::move(points));
    }
    ibvs.push_back({{"pose", r.pose},
                    {"start_offset", {r.start_offset.x(), r.start_offset.y(), r.start_offset.z()}},
                    {"final_error", r.final_error},
                    {"t", r.t},
                    {"error_px", r.error_px},
                    {"path", path},
                    {"features", features}});
  }
  json report = {{"profile", c.profile},
                 {"seed", c.seed},
                 {"trials_per_scenario", c.trials_per_scenario},
                 {"wall_time_s", c.wall_time_s},
                 {"machine", c.machine},
                 {"scenarios", scenarios},
                 {"fault_campaign", fault_campaign},
                 {"figures", {{"admittance", admittance}, {"ibvs", ibvs}}}};
  if (c.shard) {
    json groups = json::array();
    for (const auto& g : c.shard->groups) {
      groups.push_back({{"scenario", g.scenario}, {"fault", g.fault}});
    }
    report["shard"] = {{"index", c.shard->shard.index},
                       {"count", c.shard->shard.count},
                       {"campaign", c.shard->campaign},
                       {"groups", groups}};
  }
  return report;
}

std::string to_html(const CampaignResult& c) {
  std::string h =
      "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>maintbot report</title>"
      "<style>";
  h += kStyle;
  h +=
      "</style></head><body>\n<h1>maintbot — disassembly and assembly on the simulated cell</h1>\n";
  if (c.shard) {
    h += fmt::format(
        "<p class=note>This is shard <b>{}/{}</b> of a campaign: it holds only that slice of the "
        "trials (<code>maintbot merge</code> puts the shards together).</p>\n",
        c.shard->shard.index, c.shard->shard.count);
  }
  h += fmt::format(
      "<p class=note>profile <b>{}</b>, seed {}, {} trial(s) per scenario, simulated on {} in "
      "{:.1f} s wall time. Each trial randomizes the work piece pose, localization and sensor "
      "noise, then plans, decomposes at run time and executes the disassembly and the assembly "
      "through the interpreter, the switching controller and the MuJoCo cell.</p>\n",
      esc(c.profile), c.seed, c.trials_per_scenario, esc(c.machine), c.wall_time_s);
  h += "<h2>Table II — ours beside the paper's</h2>\n" + table_ii(c);
  h += "<h2>Faults and recovery (issue 9)</h2>\n" + fault_table(c);
  h += "<h2>Execution time by control mode (paper Fig. 10)</h2>\n" + mode_charts(c);
  h +=
      "<h2>Admittance control, F_des ∈ {10, 20, 30} N (paper Fig. 7)</h2>\n" + admittance_charts(c);
  h += "<h2>Image-based visual servoing from four start poses (paper Fig. 8)</h2>\n" +
       ibvs_charts(c);
  h += "<h2>Trials</h2>\n<p class=note>A trial's number opens its 3D replay (replay/ beside this "
       "page; drag to orbit, scroll to zoom).</p>\n<div id=\"maintbot-replay\" hidden></div>\n";
  for (const ScenarioMetrics& m : c.scenarios) h += trials_table(m);
  return h + "<script src=\"viewer.js\"></script>\n</body></html>\n";
}

void write_report(const CampaignResult& campaign, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError({dir.string(), 0, 0}, "cannot create the output folder: " + ec.message());
  const auto write = [&](const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throw InputError({file.string(), 0, 0}, "cannot write the report");
  };
  write(dir / "report.json", to_json(campaign).dump(2) + "\n");
  write(dir / "report.html", to_html(campaign));
  write(dir / "viewer.js", std::string(viewer_script()));
}

std::string check_shape(const json& r) {
  const auto is_ms = [](const json& v) {
    return v.is_object() && v.contains("mean") && v.contains("std") && v["mean"].is_number() &&
           v["std"].is_number();
  };
  if (!r.is_object()) return "the report is not an object";
  if (!r.contains("profile") || !r["profile"].is_string()) return "missing string 'profile'";
  if (!r.contains("seed") || !r["seed"].is_number_integer()) return "missing integer 'seed'";
  if (!r.contains("scenarios") || !r["scenarios"].is_object()) return "missing object 'scenarios'";
  for (const auto& [name, s] : r["scenarios"].items()) {
    for (const char* key :
         {"t_exe", "t_path", "t_vsc", "t_ftc", "t_n", "t_compute", "t_lower_bound"}) {
      if (!s.contains(key) || !is_ms(s[key])) {
        return fmt::format("scenarios.{}.{} is not {{mean, std}}", name, key);
      }
    }
    if (!s.contains("mp_count") || !s["mp_count"].is_number_integer()) {
      return fmt::format("scenarios.{}.mp_count is not an integer", name);
    }
    if (!s.contains("success_rate") || !s["success_rate"].is_number() ||
        s["success_rate"].get<double>() < 0.0 || s["success_rate"].get<double>() > 1.0) {
      return fmt::format("scenarios.{}.success_rate is not in [0, 1]", name);
    }
    if (!s.contains("failures") || !s["failures"].is_object()) {
      return fmt::format("scenarios.{}.failures is missing", name);
    }
    for (const char* key : {"planning", "sense_and_control", "device"}) {
      if (!s["failures"].contains(key) || !s["failures"][key].is_number_integer()) {
        return fmt::format("scenarios.{}.failures.{} is not an integer", name, key);
      }
    }
    if (!s.contains("fault") || !s["fault"].is_string()) {
      return fmt::format("scenarios.{}.fault is not a string", name);
    }
    if (!s.contains("trials") || !s["trials"].is_array()) {
      return fmt::format("scenarios.{}.trials is not a list", name);
    }
    for (std::size_t i = 0; i < s["trials"].size(); ++i) {
      const json& t = s["trials"][i];
      const auto where = [&](const char* key) {
        return fmt::format("scenarios.{}.trials[{}].{}", name, i, key);
      };
      if (!t.contains("plan") || !t["plan"].is_array()) return where("plan") + " is not a list";
      if (!t.contains("perception") || !t["perception"].is_object()) {
        return where("perception") + " is missing";
      }
      for (const char* key : {"frames", "coverage", "motion_time_s", "compute_ms",
                              "localization_ms", "max_position_error", "max_angle_error"}) {
        if (!t["perception"].contains(key) || !t["perception"][key].is_number()) {
          return where("perception") + "." + key + " is not a number";
        }
      }
      for (const char* list : {"components", "looks"}) {
        if (!t["perception"].contains(list) || !t["perception"][list].is_array()) {
          return where("perception") + "." + list + " is not a list";
        }
      }
      if (!t.contains("paths") || !t["paths"].is_object()) return where("paths") + " is missing";
      for (const char* key : {"queries", "failures", "t_plan_ms"}) {
        if (!t["paths"].contains(key) || !t["paths"][key].is_number()) {
          return where("paths") + "." + key + " is not a number";
        }
      }
      if (!t["paths"].contains("query_ms") || !t["paths"]["query_ms"].is_array()) {
        return where("paths") + ".query_ms is not a list";
      }
      if (!t.contains("faults") || !t["faults"].is_array())
        return where("faults") + " is not a list";
      for (const json& f : t["faults"]) {
        for (const char* key :
             {"fault", "injected", "detected_by", "cause", "recovery", "outcome"}) {
          if (!f.contains(key) || !f[key].is_string()) {
            return where("faults") + "[]." + key + " is not a string";
          }
        }
        for (const char* key : {"t_injected", "t_detected"}) {
          if (!f.contains(key) || !f[key].is_number()) {
            return where("faults") + "[]." + key + " is not a number";
          }
        }
      }
      if (!t.contains("safety") || !t["safety"].is_object() ||
          !t["safety"].contains("violations") || !t["safety"]["violations"].is_object()) {
        return where("safety") + ".violations is missing";
      }
      for (const char* key : {"contact_force", "joint_position", "joint_velocity",
                              "non_finite_command", "stale_not_stopped"}) {
        if (!t["safety"]["violations"].contains(key) ||
            !t["safety"]["violations"][key].is_number_integer()) {
          return where("safety") + ".violations." + key + " is not an integer";
        }
      }
    }
  }
  if (!r.contains("fault_campaign") || !r["fault_campaign"].is_array()) {
    return "missing list 'fault_campaign'";
  }
  for (const json& f : r["fault_campaign"]) {
    for (const char* key : {"success_rate", "handled_rate", "mean_detection_latency_s"}) {
      if (!f.contains(key) || !f[key].is_number()) {
        return fmt::format("fault_campaign[].{} is not a number", key);
      }
    }
  }
  return {};
}

}  // namespace maintbot::report
