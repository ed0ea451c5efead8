// The command line's parser and dispatcher: each subcommand runs in a file of its own
// (validate_command.cpp, plan_command.cpp, program_command.cpp, run_command.cpp for run and
// resume, merge_command.cpp, import_command.cpp); errors are mapped to exit codes here only.
#include "maintbot/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <ostream>

#include "maintbot/cli/internal.hpp"
#include "maintbot/core/data_dir.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/core/log.hpp"
#include "maintbot/model/loader.hpp"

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

}  // namespace

namespace internal {

fs::path resolve_scenario(const std::string& argument) {
  return fs::absolute(model::resolve_scenario(argument, scenario_search_dirs()));
}

model::Assembly load_scenario(const std::string& argument) {
  return model::load_assembly(resolve_scenario(argument));
}

model::Assembly load_assembly_file(const fs::path& file, bool lenient, std::ostream& err) {
  if (!lenient) return model::load_assembly(file);
  model::Assembly assembly = model::load_assembly(file, model::GeometryPolicy::kLenient);
  for (const model::GeometryIssue& issue : model::check_geometry(assembly)) {
    err << warning_text(issue) << "\n";
  }
  return assembly;
}

std::string warning_text(const model::GeometryIssue& issue) {
  const std::string where = issue.where.to_string();
  return (where.empty() ? "" : where + ": ") + "warning: " + issue.message;
}

model::Assembly load_scenario(const std::string& argument, bool lenient, std::ostream& err) {
  return load_assembly_file(resolve_scenario(argument), lenient, err);
}

nlohmann::json issue_json(const SourceLocation& where, const std::string& message) {
  return {{"file", where.file}, {"line", where.line}, {"col", where.column}, {"message", message}};
}

nlohmann::json geometry_warnings_json(const model::Assembly& assembly, bool lenient) {
  nlohmann::json warnings = nlohmann::json::array();
  if (!lenient) return warnings;
  for (const model::GeometryIssue& issue : model::check_geometry(assembly)) {
    nlohmann::json w = issue_json(issue.where, issue.message);
    w["contact"] = issue.contact;
    warnings.push_back(w);
  }
  return warnings;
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
  bool lenient = false;
  const std::string lenient_help =
      "geometric errors (features that do not touch, a screw off its hole's axis, a thread "
      "longer than its screw) are warnings on stderr, not exit 2";
  CLI::App* validate = app.add_subcommand("validate", "check an assembly model and summarize it");
  validate->add_option("assembly", file, "assembly.yaml, or a scenario folder or name")->required();
  validate->add_flag("--json", json, "print one JSON document on stdout (also on errors)");
  validate->add_flag("--lenient", lenient, lenient_help);

  CLI::App* program = app.add_subcommand(
      "program", "skill-primitive program the interpreter runs in the nominal state");
  program->add_option("scenario", file, "scenario folder or name, or an assembly.yaml")->required();
  program->add_flag("--json", json, "print one JSON document on stdout");
  program->add_flag("--lenient", lenient, lenient_help);
  CLI::App* plan = app.add_subcommand("plan", "disassembly and assembly plans, sdof and timing");
  CLI::App* run = app.add_subcommand(
      "run", "disassemble and reassemble on the simulated cell, measure Table II, write a report");
  internal::RunRequest request;
  std::string out_dir = "out";
  run->add_option("scenario", request.target, "a scenario folder or name, or 'all'")->required();
  run->add_option("--trials", request.trials, "trials per scenario")->check(CLI::Range(1, 1000));
  run->add_option("--seed", request.seed, "seed of the first trial");
  run->add_option("--profile", request.profile, "paper (50 Hz, the paper's gains) or fast (1 kHz)")
      ->check(CLI::IsMember({"paper", "fast"}));
  run->add_option("--out", out_dir, "folder for report.json and report.html");
  run->add_flag("--json", json, "print the report JSON on stdout");
  run->add_flag("--lenient", request.lenient, lenient_help);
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
  run->add_option("--robot", request.robot,
                  "the arm of the embedded cell: robots/NAME, NAME, arm.urdf or arm.xml "
                  "(default robots/lwa4p); or ros2:<namespace>: run against the cell 'maintbot "
                  "serve-cell' serves there (docs/ros2.md)")
      ->check([](const std::string& v) {
        return v == "ros2:" ? std::string("expected ros2:<namespace>") : std::string();
      });
  run->add_option("--ros2-interface", request.ros2_interface,
                  "IPv4 address of the interface DDS binds to (default: loopback only)");
  CLI::App* serve = app.add_subcommand(
      "serve-cell", "serve one trial's simulated cell on ROS 2 topics (DDS) until a run ends");
  internal::ServeCellRequest serve_request;
  serve->add_option("scenario", serve_request.scenario, "scenario folder or name")->required();
  serve->add_option("--namespace", serve_request.ns, "ROS 2 namespace of the topics");
  serve->add_option("--seed", serve_request.seed, "the run's --seed");
  serve->add_option("--trial", serve_request.trial, "which trial of that run (from 0)")
      ->check(CLI::Range(0, 999));
  serve->add_option("--profile", serve_request.profile, "paper or fast, as the run's")
      ->check(CLI::IsMember({"paper", "fast"}));
  serve->add_option("--variant", serve_request.variant, "none or missing_screw, as the run's")
      ->check(CLI::IsMember({"none", "missing_screw"}));
  serve->add_option("--robot", serve_request.robot,
                    "the arm: robots/NAME, NAME, arm.urdf or arm.xml (default robots/lwa4p)");
  serve->add_option("--interface", serve_request.interface_address,
                    "IPv4 address of the interface DDS binds to (default: loopback only)");
  serve
      ->add_option("--wait", serve_request.wait_s,
                   "seconds to wait for a run to connect (default 0: for ever)")
      ->check(CLI::Range(0.0, 1e6));
  serve->add_flag("--json", serve_request.json, "print the session's summary as JSON on stdout");
  CLI::App* merge =
      app.add_subcommand("merge", "merge the outputs of a campaign's shards into one report");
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
  CLI::App* import = app.add_subcommand(
      "import",
      "a STEP or IGES assembly, or an STL, OBJ or glTF mesh, to a scenario folder with an import "
      "report");
  internal::ImportRequest import_request;
  double density = 0.0;
  import->add_option("file", import_request.file,
                     "the CAD file (.step, .stp, .iges, .igs) or mesh (.stl, .obj, .gltf, .glb)")
      ->required();
  import->add_option("--out", import_request.out_dir,
                     "the scenario folder to write (default out/<file name>)");
  import->add_option("--density", density, "kg/m³ for every solid (default: per material, "
                                           "steel 7850 without one)")
      ->check(CLI::PositiveNumber);
  import->add_option("--units", import_request.units,
                     "read the file's lengths in mm, m or in instead of its declared unit (STL "
                     "and OBJ declare none: mm is assumed)")
      ->check(CLI::IsMember({"mm", "m", "in"}));
  import->add_flag("--json", json, "print the import report as one JSON document on stdout");
  plan->add_option("scenario", file, "scenario name or folder, or an assembly.yaml")->required();
  plan->add_flag("--json", json, "print one JSON document on stdout");
  plan->add_flag("--lenient", lenient, lenient_help);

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
    err << "maintbot: " << e.what() << "\n"
        << "run 'maintbot --help' for the usage\n";
    return kBadInput;
  }

  try {
    setup_logging(parse_log_level(log_level));
    if (validate->parsed()) return internal::validate_command(file, json, lenient, out, err);
    if (program->parsed()) return internal::program_command(file, json, lenient, out, err);
    if (run->parsed()) {
      request.out_dir = out_dir;
      request.json = json;
      return internal::run_command(request, out, err);
    }
    if (serve->parsed()) {
      return internal::serve_cell_command(serve_request, out, err);
    }
    if (resume->parsed()) return internal::resume_command(resume_path, out_dir, json, out, err);
    if (merge->parsed()) return internal::merge_command(merge_dirs, out_dir, json, out, err);
    if (plan->parsed()) return internal::plan_command(file, json, lenient, out, err);
    if (import->parsed()) {
      import_request.json = json;
      if (import->count("--density") > 0) import_request.density_kg_m3 = density;
      return internal::import_command(import_request, out, err);
    }
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return kBadInput;
  } catch (const ScenarioError& e) {
    err << "maintbot: " << e.what() << "\n";
    return kBadInput;
  } catch (const DeviceError& e) {
    err << "maintbot: robot device: " << e.what() << "\n";
    return kTaskFailed;
  } catch (const std::exception& e) {
    err << "maintbot: internal error: " << e.what() << "\n";
    return kTaskFailed;
  }
  err << "maintbot: no command given\n";
  return kBadInput;
}

}  // namespace maintbot::cli
