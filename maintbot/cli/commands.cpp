#include "maintbot/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/cli/internal.hpp"
#include "maintbot/core/data_dir.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/core/log.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/model/summary.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/skills/dry_run.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

// Where a bare scenario name ("valve") is looked up: ./scenarios, $MAINTBOT_SCENARIOS, and
// maintbot's own scenarios (core/data_dir.hpp).
std::vector<fs::path> scenario_search_dirs() {
  std::vector<fs::path> dirs{fs::current_path() / "scenarios"};
  if (const char* env = std::getenv("MAINTBOT_SCENARIOS")) dirs.emplace_back(env);
  dirs.emplace_back(data_dir() / "scenarios");
  return dirs;
}

model::Assembly load_scenario(const std::string& argument) {
  return model::load_assembly(internal::resolve_scenario(argument));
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

}  // namespace

namespace internal {

fs::path resolve_scenario(const std::string& argument) {
  return fs::absolute(model::resolve_scenario(argument, scenario_search_dirs()));
}

}  // namespace internal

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
  internal::RunRequest request;
  std::string out_dir = "out";
  run->add_option("scenario", request.target, "a scenario folder or name, or 'all'")->required();
  run->add_option("--trials", request.trials, "trials per scenario")->check(CLI::Range(1, 1000));
  run->add_option("--seed", request.seed, "seed of the first trial");
  run->add_option("--profile", request.profile,
                  "paper (50 Hz, the paper's gains) or fast (1 kHz)")
      ->check(CLI::IsMember({"paper", "fast"}));
  run->add_option("--out", out_dir, "folder for report.json and report.html");
  run->add_flag("--json", json, "print the report JSON on stdout");
  run->add_option("--perception", request.perception,
                  "rendered (depth frames, voxel map, ICP; default) or noise_model (truth + noise)")
      ->check(CLI::IsMember({"rendered", "noise_model"}));
  run->add_option("--path-planner", request.path_planner,
                  "transfers: rrt_connect (default, planned on the voxel map), global_search (A*) "
                  "or straight (joint-space lines)")
      ->check(CLI::IsMember({"rrt_connect", "global_search", "straight"}));
  run->add_option("--variant", request.variant,
                  "none, or missing_screw (a screw gone, the part it held turned 6 deg)")
      ->check(CLI::IsMember({"none", "missing_screw"}));
  run->add_option("--faults", request.faults,
                  "fault classes to inject, each in its own trials: all, none, or a list of "
                  "stuck_screw, cam_out, grasp_slip, ft_spikes, frame_drops, localization_error, "
                  "missing_part, stale_sensor (none = the fault-free baseline)");
  run->add_option("--journal", request.journal_path,
                  "execution journal (SQLite): the file for one trial, else a folder with "
                  "<scenario>-<trial>.sqlite per trial");
  run->add_option("--shard", request.shard,
                  "run only the i-th of N disjoint slices of the trials (i from 0); 'maintbot "
                  "merge' puts the shards' outputs together");
  run->add_flag("--resume", request.resume,
                "keep the trials an earlier run of this campaign (or shard) into the same --out "
                "finished, continue its unfinished journals (with --journal), run the rest");
  run->add_option("--progress", request.progress,
                  "auto (a bar on a terminal, else a line per trial), bar, lines, json (a JSON "
                  "object per trial) or none; always on stderr")
      ->check(CLI::IsMember({"auto", "bar", "lines", "json", "none"}));
  run->add_option("--video", request.video_dir,
                  "folder for an MP4 of each trial --video-trials chooses (720p, 30 fps)");
  run->add_option("--video-trials", request.video_trials,
                  "failed (default), all, or N: the first N trials of every scenario");
  run->add_option("--video-speed", request.video_speed,
                  "simulated seconds per second of video (default 1: real time)");
  CLI::App* merge = app.add_subcommand(
      "merge", "merge the outputs of a campaign's shards into one report");
  std::vector<std::string> merge_dirs;
  merge->add_option("shards", merge_dirs, "the shards' output folders (or report.json files)")
      ->required();
  merge->add_option("--out", out_dir, "folder for the merged report.json and report.html")
      ->required();
  merge->add_flag("--json", json, "print the merged report JSON on stdout");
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
      request.out_dir = out_dir;
      request.json = json;
      return internal::run_command(request, out, err);
    }
    if (resume->parsed()) return internal::resume_command(resume_path, out_dir, json, out, err);
    if (merge->parsed()) return internal::merge_command(merge_dirs, out_dir, json, out, err);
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
