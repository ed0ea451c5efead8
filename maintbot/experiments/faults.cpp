#include "maintbot/experiments/faults.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "maintbot/experiments/fault_setup.hpp"

namespace maintbot::experiments {
namespace {

struct FaultName {
  FaultKind kind;
  std::string_view name;
  std::string_view cls;
};
constexpr FaultName kFaultNames[] = {
    {FaultKind::kStuckScrew, "stuck_screw", "device"},
    {FaultKind::kCamOut, "cam_out", "device"},
    {FaultKind::kGraspSlip, "grasp_slip", "device"},
    {FaultKind::kForceTorqueSpikes, "ft_spikes", "sense_and_control"},
    {FaultKind::kFrameDrops, "frame_drops", "sense_and_control"},
    {FaultKind::kLocalizationError, "localization_error", "sense_and_control"},
    {FaultKind::kMissingPart, "missing_part", "planning"},
    {FaultKind::kStaleSensor, "stale_sensor", "device"},
};

std::string valid_names() {
  std::string s = "all, none";
  for (const FaultName& f : kFaultNames) s += fmt::format(", {}", f.name);
  return s;
}

SourceLocation at(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {file, 0, 0};
  return {file, static_cast<std::size_t>(mark.line) + 1, static_cast<std::size_t>(mark.column) + 1};
}

std::vector<FaultSpec> read_faults(const YAML::Node& root, const std::string& file,
                                   const model::Assembly& assembly) {
  std::vector<FaultSpec> out;
  if (!root.IsMap() || !root["faults"]) return out;
  const YAML::Node faults = root["faults"];
  if (faults.IsNull()) return out;
  if (!faults.IsSequence()) {
    throw InputError(at(file, faults), "faults: wrong type, expected a list of fault classes");
  }
  for (const YAML::Node& entry : faults) {
    FaultSpec spec;
    spec.where = at(file, entry);
    YAML::Node kind_node;  // assigning a Node writes through it: reset() re-points it
    kind_node.reset(entry);
    if (entry.IsMap()) {
      for (const auto& kv : entry) {
        const std::string key = kv.first.Scalar();
        if (key != "kind" && key != "component") {
          throw InputError(at(file, kv.first),
                           fmt::format("fault: unknown key '{}' (allowed: kind, component)", key),
                           key);
        }
      }
      if (!entry["kind"]) throw InputError(spec.where, "fault: missing key 'kind'", "kind");
      kind_node.reset(entry["kind"]);
      if (const YAML::Node c = entry["component"]) {
        if (!c.IsScalar()) throw InputError(at(file, c), "fault component: expected a name");
        spec.component = c.Scalar();
        if (!assembly.find_component(spec.component)) {
          throw InputError(at(file, c),
                           fmt::format("fault component: no component named '{}' in '{}'",
                                       spec.component, assembly.name()),
                           spec.component);
        }
      }
    }
    if (!kind_node.IsScalar()) {
      throw InputError(at(file, kind_node),
                       "fault: expected a fault class name or {kind, component}");
    }
    const std::optional<FaultKind> kind = fault_from_string(kind_node.Scalar());
    if (!kind) {
      throw InputError(at(file, kind_node),
                       fmt::format("fault: unknown class '{}' (expected one of {})",
                                   kind_node.Scalar(), valid_names().substr(11)),
                       kind_node.Scalar());
    }
    spec.kind = *kind;
    out.push_back(spec);
  }
  return out;
}

YAML::Node parse_yaml(std::string_view text, const std::string& file) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError({file, static_cast<std::size_t>(e.mark.line) + 1,
                      static_cast<std::size_t>(e.mark.column) + 1},
                     "YAML syntax error: " + e.msg);
  }
}

}  // namespace

std::string_view to_string(FaultKind kind) {
  for (const FaultName& f : kFaultNames) {
    if (f.kind == kind) return f.name;
  }
  return "?";
}

std::optional<FaultKind> fault_from_string(std::string_view name) {
  for (const FaultName& f : kFaultNames) {
    if (f.name == name) return f.kind;
  }
  return std::nullopt;
}

std::string_view fault_class(FaultKind kind) {
  for (const FaultName& f : kFaultNames) {
    if (f.kind == kind) return f.cls;
  }
  return "?";
}

std::vector<std::optional<FaultKind>> parse_fault_classes(std::string_view list) {
  std::vector<std::optional<FaultKind>> out;
  const auto add = [&](std::optional<FaultKind> k) {
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  };
  std::size_t begin = 0;
  int count = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    std::string_view name = list.substr(begin, end - begin);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    ++count;
    if (name.empty()) {
      throw InputError({}, fmt::format("--faults: entry {} of '{}' is empty (expected one of {})",
                                       count, list, valid_names()));
    }
    if (name == "all") {
      add(std::nullopt);
      for (const FaultKind k : kCampaignFaults) add(k);
    } else if (name == "none") {
      add(std::nullopt);
    } else if (const std::optional<FaultKind> k = fault_from_string(name)) {
      add(*k);
    } else {
      throw InputError({},
                       fmt::format("--faults: unknown fault class '{}' (expected one of {})", name,
                                   valid_names()),
                       std::string(name));
    }
    begin = end + 1;
  }
  return out;
}

std::vector<FaultSpec> load_scenario_faults(const std::filesystem::path& file,
                                            const model::Assembly& assembly) {
  std::ifstream in(file);
  if (!in) throw InputError({file.string(), 0, 0}, "cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario_faults(text.str(), file.string(), assembly);
}

std::vector<FaultSpec> parse_scenario_faults(std::string_view yaml, const std::string& file_label,
                                             const model::Assembly& assembly) {
  return read_faults(parse_yaml(yaml, file_label), file_label, assembly);
}

std::string fault_label(const std::vector<FaultSpec>& faults) {
  if (faults.empty()) return "none";
  std::string s;
  for (const FaultSpec& f : faults) {
    const std::string name(to_string(f.kind));
    if (s.find(name) != std::string::npos) continue;
    s += (s.empty() ? "" : "+") + name;
  }
  return s;
}

namespace internal {
namespace {

// The first twisted component of the plan (the screwdriver's when `screwdriver_only`).
std::optional<std::size_t> first_twisted(const model::Assembly& prior, const planning::Plan& plan,
                                         bool screwdriver_only) {
  for (const planning::PlanStep& s : plan.steps) {
    if (s.mp != planning::Mp::kTwist) continue;
    if (screwdriver_only && s.tool != model::ToolKind::kScrewdriver) continue;
    (void)prior;
    return s.component;
  }
  return std::nullopt;
}

std::optional<std::size_t> target_of(const model::Assembly& prior, const FaultSpec& f) {
  if (f.component.empty()) return std::nullopt;
  return prior.find_component(f.component);
}

}  // namespace

FaultSetup setup_faults(const model::Assembly& prior, const planning::Plan& plan,
                        const std::vector<FaultSpec>& faults, const sim::SimFaults& base, double t0,
                        std::uint64_t seed, const std::string& variant_description) {
  FaultSetup setup;
  setup.sim = base;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 17);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (const FaultSpec& f : faults) {
    FaultRecord r;
    r.fault = std::string(to_string(f.kind));
    r.expected_class = std::string(fault_class(f.kind));
    const auto not_applicable = [&](std::string why) {
      r.outcome = "not_applicable";
      r.explanation = std::move(why);
    };
    switch (f.kind) {
      case FaultKind::kStuckScrew: {
        std::optional<std::size_t> c = target_of(prior, f);
        if (!c) c = first_twisted(prior, plan, false);
        if (!c) {
          not_applicable("nothing in the plan is twisted");
          break;
        }
        const planning::PlanStep* step = nullptr;
        for (const planning::PlanStep& s : plan.steps) {
          if (s.component == *c && s.mp == planning::Mp::kTwist) step = &s;
        }
        const auto tool = step ? prior.find_tool(step->tool) : std::nullopt;
        const double max = tool ? prior.tools()[*tool].max_torque : 1.0;
        r.target = prior.component(*c).name;
        setup.sim.thread_friction_nm.emplace_back(r.target, 1.5 * max);
        r.injected = fmt::format("thread friction {:.2f} N·m, 1.5 × the {}'s maximum {:.2f} N·m",
                                 1.5 * max, tool ? prior.tools()[*tool].name : "tool", max);
        r.t_injected = 0.0;
        break;
      }
      case FaultKind::kCamOut: {
        std::optional<std::size_t> c = target_of(prior, f);
        if (!c) c = first_twisted(prior, plan, true);
        if (!c) {
          not_applicable("no screw is turned with the screwdriver");
          break;
        }
        r.target = prior.component(*c).name;
        setup.timed.cam_out_turn = 1;
        setup.timed.cam_out_after_rad = uniform(1.5, 4.0);
        r.injected = fmt::format(
            "the bit slips off the head after {:.2f} rad of the first "
            "loosening turn",
            setup.timed.cam_out_after_rad);
        break;
      }
      case FaultKind::kGraspSlip:
        setup.timed.grasp_slip_grasp = 1;
        setup.timed.grasp_slip_after_s = uniform(0.3, 1.5);
        r.injected = fmt::format("the first grasp slips {:.2f} s after the part was caught",
                                 setup.timed.grasp_slip_after_s);
        break;
      case FaultKind::kForceTorqueSpikes:
        setup.sim.force_torque.spike_probability = 0.002;
        setup.sim.force_torque.spike_force_n = 150.0;
        r.injected = "150 N single-sample spikes on a random force axis, p = 0.002 per 1 ms sample";
        r.t_injected = 0.0;
        break;
      case FaultKind::kFrameDrops:
        setup.sim.camera.drop_probability = 0.3;
        setup.timed.feature_loss_start_s = t0;
        setup.timed.feature_loss_duration_s = 2.5;
        r.injected =
            "30 % of the frames dropped; no marker in any frame for 2.5 s from the first "
            "fine positioning";
        break;
      case FaultKind::kLocalizationError: {
        const double angle = uniform(0.0, 2.0 * std::numbers::pi);
        const double yaw = (uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * 10.0 * std::numbers::pi / 180;
        const Vector3 shift(0.06 * std::cos(angle), 0.06 * std::sin(angle), 0.0);
        // About the work piece's own vertical through its origin: shift and yaw together.
        Pose R = Pose::Identity();
        R.linear() = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
        Pose to = Pose::Identity();
        to.translation() = prior.X_WA().translation();
        Pose T = Pose::Identity();
        T.translation() = shift;
        setup.X_error = T * to * R * to.inverse();
        setup.localization_error = true;
        r.injected = fmt::format(
            "every perceived pose moved by ({:+.3f}, {:+.3f}) m and turned "
            "{:+.0f}° about the work piece's vertical",
            shift.x(), shift.y(), yaw * 180.0 / std::numbers::pi);
        r.t_injected = 0.0;
        break;
      }
      case FaultKind::kMissingPart:
        r.injected = variant_description.empty() ? "no part could be removed from this world"
                                                 : variant_description;
        r.t_injected = 0.0;
        break;
      case FaultKind::kStaleSensor:
        setup.timed.stale_start_s = t0 + uniform(2.0, 20.0);
        setup.timed.stale_duration_s = 0.5;
        r.injected = fmt::format("joint state and wrench frozen for 0.5 s at {:.1f} s",
                                 setup.timed.stale_start_s - t0);
        break;
    }
    setup.records.push_back(r);
  }
  return setup;
}

namespace {

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The interpreter's failures this fault shows up as: its signals, on its target if it has one.
std::vector<const FailureEvent*> matching(const FaultRecord& r, const FaultEvidence& e,
                                          std::initializer_list<std::string_view> signals,
                                          double t_from) {
  std::vector<const FailureEvent*> out;
  for (const FailureEvent& ev : e.events) {
    if (ev.t < t_from - 0.5) continue;
    if (!r.target.empty() && ev.component != r.target) continue;
    if (std::find(signals.begin(), signals.end(), ev.signal) == signals.end()) continue;
    out.push_back(&ev);
  }
  return out;
}

std::string join_recoveries(const std::vector<const FailureEvent*>& events) {
  std::string s;
  for (const FailureEvent* e : events) {
    if (s.find(e->recovery) != std::string::npos) continue;
    s += (s.empty() ? "" : "; then ") + e->recovery;
  }
  return s;
}

std::string names(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& n : v) s += fmt::format("{}'{}'", s.empty() ? "" : ", ", n);
  return s;
}

}  // namespace

void evaluate_faults(std::vector<FaultRecord>& records, const FaultEvidence& e) {
  for (FaultRecord& r : records) {
    if (r.outcome == "not_applicable") continue;
    // When it really happened.
    for (const sim::InjectionEvent& inj : e.injected) {
      const bool same = (r.fault == "grasp_slip" && inj.fault == "grasp_slip") ||
                        (r.fault == "frame_drops" && inj.fault == "feature_loss") ||
                        (r.fault == "cam_out" && inj.fault == "cam_out") ||
                        (r.fault == "stale_sensor" && inj.fault == "stale_sensor");
      if (same && r.t_injected < 0.0) {
        r.t_injected = std::max(0.0, inj.t - e.t0);
        r.injected += "; " + inj.detail;
      }
    }
    if (r.t_injected < 0.0) {
      r.outcome = "not_triggered";
      r.explanation = "the moment the fault waits for never came in this run";
      continue;
    }
    std::vector<const FailureEvent*> seen;
    if (r.fault == "stuck_screw") {
      seen = matching(r, e, {"torque_limit"}, r.t_injected);
    } else if (r.fault == "cam_out") {
      seen = matching(r, e, {"cam_out"}, r.t_injected);
    } else if (r.fault == "grasp_slip") {
      seen = matching(r, e, {"grasp_lost"}, r.t_injected);
      if (!seen.empty()) r.target = seen.front()->component;
    } else if (r.fault == "frame_drops") {
      seen = matching(r, e, {"features_lost"}, r.t_injected);
    } else if (r.fault == "localization_error") {
      seen =
          matching(r, e, {"features_lost", "contact_not_found", "force_limit", "goal_not_reached"},
                   r.t_injected);
    } else if (r.fault == "ft_spikes") {
      seen = matching(r, e, {"force_limit"}, r.t_injected);
    }
    if (!seen.empty()) {
      r.detected = true;
      r.detected_by = seen.front()->signal;
      r.t_detected = seen.front()->t;
      r.cause = seen.front()->cause;
      // Only the recoveries of this fault's own component (a later, unrelated failure elsewhere
      // is the trial's, not the fault's).
      std::vector<const FailureEvent*> same_part;
      for (const FailureEvent* ev : seen) {
        if (ev->component == seen.front()->component) same_part.push_back(ev);
      }
      for (const FailureEvent& ev : e.events) {
        if (ev.component == seen.front()->component && ev.t >= seen.front()->t &&
            std::find(same_part.begin(), same_part.end(), &ev) == same_part.end()) {
          same_part.push_back(&ev);
        }
      }
      std::sort(same_part.begin(), same_part.end(),
                [](const FailureEvent* a, const FailureEvent* b) { return a->t < b->t; });
      r.recovery = join_recoveries(same_part);
    }
    // Faults seen by monitors rather than by a skill primitive's stop condition.
    if (r.fault == "ft_spikes" && e.spikes_rejected > 0 && !r.detected) {
      r.detected = true;
      r.detected_by = "F/T spike filter (median of the last three 1 kHz samples)";
      r.t_detected = std::max(0.0, e.first_spike_t - e.t0);
      r.cause = "sense_and_control";
      r.recovery = fmt::format("{} spike samples rejected before they reached the control laws",
                               e.spikes_rejected);
    }
    if (r.fault == "stale_sensor" && e.safety.stale_episodes > 0) {
      r.detected = true;
      r.detected_by = "controller watchdog (joint state or wrench older than 50 ms)";
      r.t_detected = r.t_injected;
      r.cause = "device";
      r.recovery = fmt::format(
          "protective stop (arm at rest after {:.2f} s), resumed when the "
          "data was fresh",
          e.safety.longest_stop_s);
    }
    if (r.fault == "missing_part") {
      std::vector<std::string> absent;
      for (const ComponentPerception& c : e.perceived) {
        if (!c.in_world && c.status == "absent") absent.push_back(c.component);
      }
      if (!absent.empty()) {
        r.detected = true;
        r.detected_by = "perception (the survey found no points where the part should be)";
        r.t_detected = 0.0;
        r.cause = "planning";
        r.target = absent.front();
        r.recovery = fmt::format("planned without {}", names(absent));
      }
    }
    if (r.fault == "localization_error" && !r.detected) {
      r.recovery = "none needed: fine positioning servoed onto the real markers";
    }

    // How it ended.
    if (r.fault == "stuck_screw" && has(e.unremovable, r.target)) {
      r.outcome = e.reason.find(r.target) != std::string::npos ? "explained_failure" : "failed";
      std::vector<std::string> others;
      for (const std::string& n : e.not_removed) {
        if (n != r.target) others.push_back(n);
      }
      r.explanation = fmt::format(
          "'{}' cannot be removed: its thread holds beyond the tool's maximum torque (the torque "
          "limit stopped every turn); {}{}",
          r.target,
          others.empty() ? "nothing else depends on it"
                         : fmt::format("left in place with it: {}", names(others)),
          e.success ? "" : fmt::format("; the run: {}", e.reason));
      continue;
    }
    if (e.success) {
      r.outcome = r.detected ? "recovered" : "tolerated";
      if (!r.detected) r.explanation = "no stop condition or monitor fired; the task succeeded";
    } else {
      r.outcome = "failed";
      r.explanation = e.reason;
    }
  }
}

}  // namespace internal
}  // namespace maintbot::experiments
