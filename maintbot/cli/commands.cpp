#include "maintbot/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/core/error.hpp"
#include "maintbot/core/log.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/model/summary.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/experiments/campaign.hpp"
#include "maintbot/journal/journal.hpp"
#include "maintbot/report/report.hpp"
#include "maintbot/skills/dry_run.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

// Where a bare scenario name ("valve") is looked up: ./scenarios, $MAINTBOT_SCENARIOS, and the
// source tree this binary was built from.
std::vector<fs::path> scenario_search_dirs() {
  std::vector<fs::path> dirs{fs::current_path() / "scenarios"};
  if (const char* env = std::getenv("MAINTBOT_SCENARIOS")) dirs.emplace_back(env);
  dirs.emplace_back(fs::path(MAINTBOT_SOURCE_DIR) / "scenarios");
  return dirs;
}

fs::path resolve_scenario(const std::string& argument) {
  return fs::absolute(model::resolve_scenario(argument, scenario_search_dirs()));
}

model::Assembly load_scenario(const std::string& argument) {
  return model::load_assembly(resolve_scenario(argument));
}

nlohmann::json vec_json(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json assembly_json(const model::Assembly& a) {
  nlohmann::json components = nlohmann::json::array();
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const model::Component& c = a.component(i);
    components.push_back({{"name", c.name},
                          {"kind", model::to_string(c.kind)},
                          {"mass", c.mass},
                          {"position", vec_json(a.X_WC(i).translation())},
                          {"features", c.features.size()},
                          {"markers", c.markers_C.size()}});
  }
  nlohmann::json contacts = nlohmann::json::array();
  for (const model::Contact& k : a.contacts()) {
    contacts.push_back({{"name", k.name},
                        {"type", model::to_string(k.type)},
                        {"a", a.component(k.component_a).name},
                        {"b", a.component(k.component_b).name}});
  }
  nlohmann::json tools = nlohmann::json::array();
  for (const model::Tool& t : a.tools()) {
    tools.push_back({{"name", t.name}, {"kind", model::to_string(t.kind)}});
  }
  return {{"name", a.name()},
          {"valid", true},
          {"components", components},
          {"contacts", contacts},
          {"tools", tools}};
}

nlohmann::json steps_json(const model::Assembly& a, const planning::Plan& plan) {
  nlohmann::json steps = nlohmann::json::array();
  for (const planning::PlanStep& s : plan.steps) {
    steps.push_back({{"mp", planning::to_string(s.mp)},
                     {"component", a.component(s.component).name},
                     {"tool", model::to_string(s.tool)},
                     {"direction", vec_json(s.direction_W)},
                     {"travel", s.travel},
                     {"clear_travel", s.clear_travel},
                     {"pitch", s.pitch},
                     {"sdof", planning::to_string(s.sdof)}});
  }
  return steps;
}

nlohmann::json plan_json(const model::Assembly& a, const planning::TaskPlan& plan) {
  nlohmann::json sdof = nlohmann::json::object();
  nlohmann::json components = nlohmann::json::array();
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const planning::ComponentState& s = plan.initial[i];
    if (!s.present) continue;
    sdof[a.component(i).name] = planning::to_string(s.space.sdof);
    nlohmann::json c{{"name", a.component(i).name},
                     {"sdof", planning::to_string(s.space.sdof)},
                     {"directions", s.space.directions.size()}};
    if (s.space.sdof != planning::Sdof::kFix) c["chosen_direction"] = vec_json(s.space.chosen_W);
    if (s.space.rotation) {
      c["rotation_axis"] = vec_json(s.space.rotation->axis_W);
      c["helical"] = s.space.rotation->helical;
    }
    components.push_back(c);
  }
  return {{"name", a.name()},
          {"samples", plan.samples.size()},
          {"disassembly", steps_json(a, plan.disassembly)},
          {"assembly", steps_json(a, plan.assembly)},
          {"sdof", sdof},
          {"components", components},
          {"mp_count", plan.disassembly.steps.size() + plan.assembly.steps.size()},
          {"planning_time_ms", plan.planning_time_ms}};
}

std::string plan_text(const model::Assembly& a, const planning::TaskPlan& plan) {
  std::string text =
      fmt::format("plan '{}': {} components, {} sphere samples, {:.3f} ms\n", a.name(),
                  a.components().size(), plan.samples.size(), plan.planning_time_ms);
  text += "sdof at the start:\n";
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const planning::ComponentState& s = plan.initial[i];
    if (!s.present) {
      text += fmt::format("  {:<16} absent\n", a.component(i).name);
      continue;
    }
    text += fmt::format("  {:<16} {:<5} {} direction{}{}\n", a.component(i).name,
                        planning::to_string(s.space.sdof), s.space.directions.size(),
                        s.space.directions.size() == 1 ? "" : "s",
                        a.component(i).is_base() ? " (base)" : "");
  }
  for (const planning::Plan* p : {&plan.disassembly, &plan.assembly}) {
    text += fmt::format("{} ({} MP):\n", planning::to_string(p->sense), p->steps.size());
    for (std::size_t k = 0; k < p->steps.size(); ++k) {
      const planning::PlanStep& s = p->steps[k];
      text += fmt::format("  {:>3}. {:<5} {:<16} {:<11} dir ({:+.3f}, {:+.3f}, {:+.3f})", k + 1,
                          planning::to_string(s.mp), a.component(s.component).name,
                          model::to_string(s.tool), s.direction_W.x(), s.direction_W.y(),
                          s.direction_W.z());
      if (s.travel > 0.0) text += fmt::format("  travel {:.4f} m", s.travel);
      if (s.pitch > 0.0) text += fmt::format("  pitch {:.4f} m", s.pitch);
      text += "\n";
    }
  }
  return text;
}

// Runs the interpreter on the nominal dry-run executor (every move reaches its goal), so the
// listing is the program of the paper's Fig. 11 with the rule that decided each AP.
int print_program(const model::Assembly& assembly, const planning::TaskPlan& task_plan, bool json,
                  std::ostream& out, std::ostream& err) {
  skills::SkillParameters parameters;
  parameters.X_WT_home = pose_from_xyz_rpy(Vector3(0.45, 0.0, 0.35), Vector3(M_PI, 0.0, M_PI));
  const skills::Interpreter interpreter(assembly, parameters);
  skills::NominalExecutor executor(assembly);
  skills::WorldState world = skills::WorldState::nominal(assembly, parameters.X_WT_home);
  nlohmann::json listing = nlohmann::json::array();
  std::string text;
  double t = 0.0;
  for (const planning::Plan* plan : {&task_plan.disassembly, &task_plan.assembly}) {
    const skills::RunResult run = interpreter.run(*plan, executor, world, {}, t);
    if (!run.success) {
      err << "maintbot: the nominal program failed: " << run.reason << "\n";
      return kTaskFailed;
    }
    t = run.log.empty() ? t : run.log.back().t_end;
    for (const skills::ApRecord& rec : run.log) {
      const skills::SkillPrimitive& ap = rec.ap;
      const std::string tool = ap.tau.tool ? assembly.tools()[*ap.tau.tool].name : "/";
      const std::string component = ap.component ? assembly.component(*ap.component).name : "";
      const planning::PlanStep& step = plan->steps[ap.mp_index];
      const std::string mp = fmt::format("{}({}, {})", planning::to_string(step.mp),
                                         assembly.component(step.component).name,
                                         model::to_string(step.tool));
      listing.push_back({{"ap", ap.name},
                         {"sense", planning::to_string(plan->sense)},
                         {"mp", mp},
                         {"component", component},
                         {"frame", skills::to_string(ap.hm.frame)},
                         {"control", skills::describe(ap.hm.control)},
                         {"tool", tool},
                         {"cmd", skills::to_string(ap.tau.cmd)},
                         {"stop", skills::describe(ap.lambda)},
                         {"rule", ap.rule},
                         {"t_start", rec.t_start},
                         {"t_end", rec.t_end}});
      text += fmt::format("{:>4} {:<11} {:<10} {:<26} {:<6} {:<27} {:<12} {:<9} {}\n",
                          listing.size(), plan->sense == planning::PlanSense::kDisassembly ? "disassembly" : "assembly",
                          ap.name, mp, skills::to_string(ap.hm.frame),
                          skills::describe(ap.hm.control), tool, skills::to_string(ap.tau.cmd),
                          ap.rule);
    }
  }
  if (json) {
    out << listing.dump(2) << "\n";
  } else {
    out << fmt::format("program '{}': {} skill primitives, {:.1f} s nominal\n", assembly.name(),
                       listing.size(), t)
        << text;
  }
  return kSuccess;
}

// How `run` perceives and moves (issue 8), and the world it runs in.
struct RunChoices {
  std::string perception = "rendered";
  std::string path_planner = "rrt_connect";
  std::string variant = "none";
  std::string faults;  // --faults: empty, none, all or a list of fault classes
};

// Shape-checks, writes and prints a campaign's report; the exit code says whether every trial
// succeeded.
int report_campaign(const experiments::CampaignResult& campaign, const std::string& out_dir,
                    bool json, std::ostream& out, std::ostream& err) {
  const nlohmann::json document = report::to_json(campaign);
  if (const std::string shape = report::check_shape(document); !shape.empty()) {
    err << "maintbot: internal error: the report does not have its documented shape: " << shape
        << "\n";
    return kTaskFailed;
  }
  report::write_report(campaign, out_dir);
  bool all_succeeded = true;
  for (const experiments::ScenarioMetrics& m : campaign.scenarios) {
    all_succeeded = all_succeeded && m.success_rate >= 1.0;
  }
  if (json) {
    out << document.dump(2) << "\n";
  } else {
    out << fmt::format("{:<18} {:>9} {:>8} {:>8} {:>8} {:>8} {:>5} {:>5}\n", "scenario", "t_exe[s]",
                       "t_path", "t_vsc", "t_ftc", "t_n", "|MP|", "S");
    for (const experiments::ScenarioMetrics& m : campaign.scenarios) {
      out << fmt::format("{:<18} {:>9.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>5} {:>5.2f}\n",
                         m.name, m.t_exe.mean, m.t_path.mean, m.t_vsc.mean, m.t_ftc.mean,
                         m.t_n.mean, m.mp_count, m.success_rate);
    }
    const std::vector<experiments::FaultSummary> faults =
        experiments::summarize_faults(campaign.scenarios);
    if (!faults.empty()) {
      out << fmt::format("\n{:<18} {:<19} {:>6} {:>5} {:>9} {:>8} {:>9} {:>9} {:>9} {:>6} {:>9}\n",
                         "scenario", "fault", "trials", "S", "S(none)", "handled", "recovered",
                         "explained", "tolerated", "failed", "violations");
      for (const experiments::FaultSummary& f : faults) {
        out << fmt::format(
            "{:<18} {:<19} {:>6} {:>5.2f} {:>9} {:>8.2f} {:>9} {:>9} {:>9} {:>6} {:>9}\n",
            f.scenario, f.fault, f.trials, f.success_rate,
            f.baseline_success_rate < 0 ? std::string("-")
                                        : fmt::format("{:.2f}", f.baseline_success_rate),
            f.handled_rate(), f.recovered, f.explained_failures, f.tolerated, f.failed,
            f.safety_violations);
      }
    }
    out << fmt::format("report: {}/report.html ({:.1f} s wall time)\n", out_dir,
                       campaign.wall_time_s);
  }
  return all_succeeded ? kSuccess : kTaskFailed;
}

// `--journal PATH`: a run of one trial writes its journal to PATH, unless PATH is a directory; a
// run of several trials (or into a directory) writes PATH/<scenario>-<trial index>.sqlite. No
// journal is overwritten: an existing one is refused before anything runs.
std::vector<std::vector<fs::path>> journal_paths(const std::string& path,
                                                 const std::vector<model::Assembly>& scenarios,
                                                 int trials) {
  std::vector<std::vector<fs::path>> paths(scenarios.size());
  if (path.empty()) return paths;
  const bool single = scenarios.size() == 1 && trials == 1 && !fs::is_directory(path);
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    for (int k = 0; k < trials; ++k) {
      const fs::path file =
          single ? fs::path(path)
                 : fs::path(path) / fmt::format("{}-{}.sqlite", scenarios[s].name(), k);
      if (fs::exists(file)) {
        throw journal::JournalError(
            file, "exists already; resume it with 'maintbot resume' or remove it");
      }
      paths[s].push_back(file);
    }
  }
  return paths;
}

int run_campaign_command(const std::string& target, int trials, std::uint64_t seed,
                         const std::string& profile, const std::string& out_dir,
                         const std::string& journal_path, bool json, const RunChoices& choices,
                         std::ostream& out, std::ostream& err) {
  std::vector<fs::path> files;
  if (target == "all") {
    for (const char* name : {"peg_in_hole", "panel", "cooling_lubricant", "valve"}) {
      files.push_back(resolve_scenario(name));
    }
  } else {
    files.push_back(resolve_scenario(target));
  }
  std::vector<model::Assembly> scenarios;
  for (const fs::path& file : files) scenarios.push_back(model::load_assembly(file));
  experiments::CampaignOptions options;
  // Faults (issue 9): the classes of --faults, each in its own trials, and the scenario's own.
  if (!choices.faults.empty()) {
    options.fault_classes = experiments::parse_fault_classes(choices.faults);
  }
  bool any_faults = false;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    options.scenario_faults.push_back(experiments::load_scenario_faults(files[s], scenarios[s]));
    any_faults = any_faults || !options.scenario_faults.back().empty();
  }
  for (const auto& k : options.fault_classes) any_faults = any_faults || k.has_value();
  if (any_faults && !journal_path.empty()) {
    throw InputError({},
                     "--journal: a run with injected faults cannot be journaled (the fault "
                     "injector's state is not in the journal, so it could not resume)");
  }
  options.profile = profile;
  options.seed = seed;
  options.trials = trials;
  options.perception = experiments::parse_perception_mode(choices.perception);
  options.transfers = experiments::parse_transfer_method(choices.path_planner);
  options.variant = choices.variant == "none" ? "" : choices.variant;
  options.arm_mjcf = (fs::path(MAINTBOT_SOURCE_DIR) / "robots" / "lwa4p" / "lwa4p.xml").string();
  if (isatty(STDERR_FILENO)) {
    options.progress = [&err](int done, int total) {
      constexpr int kWidth = 40;
      const int filled = kWidth * done / std::max(total, 1);
      err << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
          << std::string(static_cast<std::size_t>(kWidth - filled), ' ') << "] " << done << "/"
          << total << " trials" << (done == total ? "\n" : "") << std::flush;
    };
  }
  const std::vector<std::vector<fs::path>> journals =
      journal_paths(journal_path, scenarios, trials);
  if (!journal_path.empty()) {
    options.journal = [&](std::size_t s, const experiments::TrialOptions& t) {
      return journal::Journal::create(journals[s][static_cast<std::size_t>(t.index)],
                                      {files[s], seed, trials}, scenarios[s]);
    };
  }
  const experiments::CampaignResult campaign = experiments::run_campaign(scenarios, options);
  return report_campaign(campaign, out_dir, json, out, err);
}

// `maintbot resume`: rebuilds the journaled trial, replays its completed primitives, restores the
// cell and the executor, runs the rest and reports as `run` would have.
int resume_command(const std::string& path, const std::string& out_dir, bool json,
                   std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  const journal::ResumePoint point = journal::Journal::read(path);
  const model::Assembly prior = model::load_assembly(point.context.scenario);
  const std::unique_ptr<journal::Journal> journal = journal::Journal::resume(path, point, prior);
  spdlog::info("resuming '{}' (seed {}) after {} completed primitives{}", prior.name(),
               point.options.seed, point.resume.done.size(),
               point.interrupted.empty() ? "" : "; interrupted in " + point.interrupted);
  experiments::TrialRecord record =
      experiments::run_trial(prior, point.options, journal.get(), &point.resume);
  experiments::CampaignOptions options;
  options.profile = point.options.profile;
  options.seed = point.context.campaign_seed;
  options.trials = 1;
  experiments::CampaignResult campaign =
      experiments::campaign_of_trials(prior.name(), {std::move(record)}, options);
  campaign.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report_campaign(campaign, out_dir, json, out, err);
}

}  // namespace

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"maintbot: autonomous disassembly and assembly for maintenance with a robot arm",
               "maintbot"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off");

  std::string file;
  bool json = false;
  CLI::App* validate = app.add_subcommand("validate", "check an assembly model and summarize it");
  validate->add_option("assembly", file, "assembly.yaml, or a scenario folder or name")->required();
  validate->add_flag("--json", json, "print one JSON document on stdout");

  CLI::App* program = app.add_subcommand(
      "program", "skill-primitive program the interpreter runs in the nominal state");
  program->add_option("scenario", file, "scenario folder or name, or an assembly.yaml")->required();
  program->add_flag("--json", json, "print one JSON document on stdout");
  CLI::App* plan = app.add_subcommand("plan", "disassembly and assembly plans, sdof and timing");
  CLI::App* run = app.add_subcommand(
      "run", "disassemble and reassemble on the simulated cell, measure Table II, write a report");
  std::string run_target;
  int trials = 5;
  std::uint64_t seed = 1;
  std::string profile = "fast";
  std::string out_dir = "out";
  run->add_option("scenario", run_target, "a scenario folder or name, or 'all'")->required();
  run->add_option("--trials", trials, "trials per scenario")->check(CLI::Range(1, 1000));
  run->add_option("--seed", seed, "seed of the first trial");
  run->add_option("--profile", profile, "paper (50 Hz, the paper's gains) or fast (1 kHz)")
      ->check(CLI::IsMember({"paper", "fast"}));
  run->add_option("--out", out_dir, "folder for report.json and report.html");
  run->add_flag("--json", json, "print the report JSON on stdout");
  RunChoices choices;
  run->add_option("--perception", choices.perception,
                  "rendered (depth frames, voxel map, ICP; default) or noise_model (truth + noise)")
      ->check(CLI::IsMember({"rendered", "noise_model"}));
  run->add_option("--path-planner", choices.path_planner,
                  "transfers: rrt_connect (default, planned on the voxel map), global_search (A*) "
                  "or straight (joint-space lines)")
      ->check(CLI::IsMember({"rrt_connect", "global_search", "straight"}));
  run->add_option("--variant", choices.variant,
                  "none, or missing_screw (a screw gone, the part it held turned 6 deg)")
      ->check(CLI::IsMember({"none", "missing_screw"}));
  std::string journal_path;
  run->add_option("--faults", choices.faults,
                  "fault classes to inject, each in its own trials: all, none, or a list of "
                  "stuck_screw, cam_out, grasp_slip, ft_spikes, frame_drops, localization_error, "
                  "missing_part, stale_sensor (none = the fault-free baseline)");
  run->add_option("--journal", journal_path,
                  "execution journal (SQLite): the file for one trial, else a folder with "
                  "<scenario>-<trial>.sqlite per trial");
  CLI::App* resume = app.add_subcommand(
      "resume", "continue a journaled run after its process was stopped, and report it");
  std::string resume_path;
  resume->add_option("journal", resume_path, "the run's journal (.sqlite)")->required();
  resume->add_option("--out", out_dir, "folder for report.json and report.html");
  resume->add_flag("--json", json, "print the report JSON on stdout");
  plan->add_option("scenario", file, "scenario name or folder, or an assembly.yaml")->required();
  plan->add_flag("--json", json, "print one JSON document on stdout");

  // CLI11 wants argv-order arguments, last first.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kSuccess;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kSuccess;
  } catch (const CLI::ParseError& e) {
    err << "maintbot: " << e.what() << "\n" << "run 'maintbot --help' for the usage\n";
    return kBadInput;
  }

  try {
    setup_logging(parse_log_level(log_level));
    if (validate->parsed()) {
      const model::Assembly assembly = load_scenario(file);
      if (json) {
        out << assembly_json(assembly).dump(2) << "\n";
      } else {
        out << model::summarize(assembly) << "valid\n";
      }
      return kSuccess;
    }
    if (program->parsed()) {
      const model::Assembly assembly = load_scenario(file);
      const planning::TaskPlan task_plan = planning::TaskPlanner().plan(assembly);
      if (!task_plan.complete()) {
        err << "maintbot: " << planning::describe_blockage(assembly, task_plan) << "\n";
        return kBadInput;
      }
      return print_program(assembly, task_plan, json, out, err);
    }
    if (run->parsed()) {
      return run_campaign_command(run_target, trials, seed, profile, out_dir, journal_path, json,
                                  choices, out, err);
    }
    if (resume->parsed()) return resume_command(resume_path, out_dir, json, out, err);
    if (plan->parsed()) {
      const model::Assembly assembly = load_scenario(file);
      const planning::TaskPlan task_plan = planning::TaskPlanner().plan(assembly);
      if (!task_plan.complete()) {
        err << "maintbot: " << planning::describe_blockage(assembly, task_plan) << "\n";
        return kBadInput;
      }
      if (json) {
        out << plan_json(assembly, task_plan).dump(2) << "\n";
      } else {
        out << plan_text(assembly, task_plan);
      }
      return kSuccess;
    }
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return kBadInput;
  } catch (const ScenarioError& e) {
    err << "maintbot: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "maintbot: internal error: " << e.what() << "\n";
    return kTaskFailed;
  }
  err << "maintbot: no command given\n";
  return kBadInput;
}

}  // namespace maintbot::cli
