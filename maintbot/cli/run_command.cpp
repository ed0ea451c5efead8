// `maintbot run` and `maintbot resume`: a campaign (or one resumed trial) on the simulated cell,
// reported as report.json and report.html.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/cli/progress.hpp"
#include "maintbot/cli/trial_store.hpp"
#include "maintbot/cli/video_output.hpp"
#include "maintbot/core/data_dir.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/experiments/campaign.hpp"
#include "maintbot/experiments/record_json.hpp"
#include "maintbot/experiments/remote_trial.hpp"
#include "maintbot/experiments/shard.hpp"
#include "maintbot/journal/journal.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/report/read.hpp"
#include "maintbot/report/replay.hpp"
#include "maintbot/report/report.hpp"
#include "maintbot/ros2/dds_robot.hpp"
#include "maintbot/sim/arm_kinematics.hpp"

namespace maintbot::cli::internal {
namespace {

namespace fs = std::filesystem;

// `--journal PATH`: a run of one trial writes its journal to PATH, unless PATH is a directory; a
// run of several trials (or into a directory) writes PATH/<scenario>-<trial index>.sqlite. No
// journal is overwritten: an existing one is refused before anything runs, unless the run
// resumes (then it is continued, or read when it finished).
std::vector<std::vector<fs::path>> journal_paths(const std::string& path,
                                                 const std::vector<model::Assembly>& scenarios,
                                                 int trials, bool resume) {
  std::vector<std::vector<fs::path>> paths(scenarios.size());
  if (path.empty()) return paths;
  const bool single = scenarios.size() == 1 && trials == 1 && !fs::is_directory(path);
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    for (int k = 0; k < trials; ++k) {
      const fs::path file =
          single ? fs::path(path)
                 : fs::path(path) / fmt::format("{}-{}.sqlite", scenarios[s].name(), k);
      if (!resume && fs::exists(file)) {
        throw journal::JournalError(
            file,
            "exists already; resume it with 'maintbot resume' (or 'maintbot run ... "
            "--resume'), or remove it");
      }
      paths[s].push_back(file);
    }
  }
  return paths;
}

// A trial's journal left by an earlier run of a resumed campaign: its record when it finished,
// else the trial continued from where the journal stops. nullopt: run the trial anew (no
// journal, or one killed before its run header).
std::optional<experiments::TrialRecord> continue_journal(const fs::path& file,
                                                         const model::Assembly& prior) {
  if (!fs::exists(file)) return std::nullopt;
  const journal::JournalProgress progress = journal::read_progress(file);
  if (progress.finished) {
    return experiments::trial_from_json(nlohmann::json::parse(progress.result), file.string());
  }
  if (!progress.started) {
    fs::remove(file);
    return std::nullopt;
  }
  const journal::ResumePoint point = journal::Journal::read(file);
  const std::unique_ptr<journal::Journal> journal = journal::Journal::resume(file, point, prior);
  spdlog::info("continuing the journaled trial {} after {} completed primitives", file.string(),
               point.resume.done.size());
  return experiments::run_trial(prior, point.options, journal.get(), &point.resume);
}

// `--robot ros2:NS`: every trial against the cell `maintbot serve-cell` serves on NS, which must
// have drawn the same trial. What a trial over the wire cannot do yet is refused before it runs.
void run_over_ros2(const RunRequest& request, const std::vector<model::Assembly>& scenarios,
                   experiments::CampaignOptions& options) {
  const std::string ns = request.robot.substr(5);
  const auto refuse = [](const std::string& why) { throw InputError({}, why, "--robot"); };
  if (scenarios.size() != 1 || request.trials != 1) {
    refuse("--robot ros2: runs one trial of one scenario against the one cell serve-cell serves");
  }
  if (!request.journal_path.empty() || !request.shard.empty() || !request.video_dir.empty()) {
    refuse("--robot ros2: no --journal, --shard or --video (the cell is in another process)");
  }
  experiments::TrialOptions probe;
  probe.perception = options.perception;
  for (const auto& k : options.fault_classes) {
    if (k) probe.faults.push_back({});
  }
  if (!options.scenario_faults.front().empty()) probe.faults.push_back({});
  if (std::string why = experiments::remote_trial_unsupported(probe); !why.empty()) {
    refuse("--robot ros2: a trial over ros2 " + why);
  }
  ros2::WireOptions wire;
  wire.ns = ns;
  wire.domain_id = ros2_domain_id();
  wire.interface_address = request.ros2_interface;
  options.workers = 1;
  options.record_replays = false;
  options.run_trial = [&scenarios, wire](std::size_t s, const experiments::TrialOptions& t) {
    ros2::DdsRobot robot(wire);
    const ros2::CellInfo& cell = robot.cell();
    if (cell.scenario != scenarios[s].name() || cell.seed != t.seed || cell.trial != t.index ||
        cell.profile != t.profile || cell.perception != experiments::to_string(t.perception)) {
      throw InputError(
          {},
          fmt::format("the cell on '{}' serves '{}' trial {} (seed {}, profile {}, perception {}); "
                      "this run asks for '{}' trial {} (seed {}, profile {}, perception {})",
                      wire.ns, cell.scenario, cell.trial, cell.seed, cell.profile, cell.perception,
                      scenarios[s].name(), t.index, t.seed, t.profile,
                      experiments::to_string(t.perception)),
          "--robot");
    }
    spdlog::info("running '{}' trial {} against the cell on rt/{}/", cell.scenario, t.index,
                 wire.ns);
    const experiments::RemoteCell remote{robot, cell.tool_offsets_X_KT, [&robot, &t] {
                                           return experiments::trial_from_json(
                                               robot.request_score({{"trial", t.index}}),
                                               "the cell's score");
                                         }};
    return experiments::run_remote_trial(scenarios[s], t, remote);
  };
}

}  // namespace

int run_command(const RunRequest& request, std::ostream& out, std::ostream& err) {
  std::vector<fs::path> files;
  if (request.target == "all") {
    for (const char* name : {"peg_in_hole", "panel", "cooling_lubricant", "valve"}) {
      files.push_back(resolve_scenario(name));
    }
  } else {
    files.push_back(resolve_scenario(request.target));
  }
  std::vector<model::Assembly> scenarios;
  for (const fs::path& file : files) {
    scenarios.push_back(load_assembly_file(file, request.lenient, err));
  }
  experiments::CampaignOptions options;
  // Faults (issue 9): the classes of --faults, each in its own trials, and the scenario's own.
  if (!request.faults.empty()) {
    options.fault_classes = experiments::parse_fault_classes(request.faults);
  }
  bool any_faults = false;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    options.scenario_faults.push_back(experiments::load_scenario_faults(files[s], scenarios[s]));
    any_faults = any_faults || !options.scenario_faults.back().empty();
  }
  for (const auto& k : options.fault_classes) any_faults = any_faults || k.has_value();
  if (any_faults && !request.journal_path.empty()) {
    throw InputError({},
                     "--journal: a run with injected faults cannot be journaled (the fault "
                     "injector's state is not in the journal, so it could not resume)");
  }
  options.profile = request.profile;
  options.seed = request.seed;
  options.trials = request.trials;
  options.perception = experiments::parse_perception_mode(request.perception);
  options.transfers = execution::parse_transfer_method(request.path_planner);
  options.variant = request.variant == "none" ? "" : request.variant;
  const bool over_ros2 = request.robot.starts_with("ros2:");
  options.arm_mjcf = request.robot.empty() || over_ros2 ? default_arm_file().string()
                                                        : sim::resolve_arm_file(request.robot);
  if (!request.shard.empty()) options.shard = experiments::parse_shard(request.shard);
  const VideoRequest video{request.video_dir, request.video_trials, request.video_speed};
  check_video_request(video);
  const ProgressMode progress = parse_progress_mode(request.progress, isatty(STDERR_FILENO) == 1);
  const std::vector<std::vector<fs::path>> journals =
      journal_paths(request.journal_path, scenarios, request.trials, request.resume);
  const TrialStore store(request.out_dir, experiments::campaign_signature(scenarios, options),
                         options.shard, request.resume);
  const auto print = progress_printer(progress, err);
  options.record_replays = true;
  const fs::path out_dir = request.out_dir;
  options.on_trial = [&store, print, out_dir, video](const experiments::TrialDone& done) {
    if (!done.reused) {
      store.save(done.group, done.record);
      report::write_replay(out_dir, done.record, done.group);
      if (wants_video(video, done.record)) {
        const fs::path file = write_trial_video(video, done.group, done.record);
        spdlog::info("video of {}: {}", experiments::trial_name(done.group, done.record.index),
                     file.string());
      }
    }
    if (print) print(done);
  };
  const auto scenario_of = [&](const experiments::TrialGroup& group) {
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      if (scenarios[s].name() == group.scenario) return s;
    }
    throw std::logic_error("a trial group of no scenario");
  };
  if (request.resume) {
    options.completed =
        [&](const experiments::TrialGroup& group,
            const experiments::TrialOptions& t) -> std::optional<experiments::TrialRecord> {
      if (std::optional<experiments::TrialRecord> record = store.find(group, t)) return record;
      if (request.journal_path.empty()) return std::nullopt;
      const std::size_t s = scenario_of(group);
      std::optional<experiments::TrialRecord> record =
          continue_journal(journals[s][static_cast<std::size_t>(t.index)], scenarios[s]);
      if (record) {
        store.save(group, *record);
        report::write_replay(request.out_dir, *record, group);  // from where it was continued
      }
      return record;
    };
  }
  if (!request.journal_path.empty()) {
    options.journal = [&](std::size_t s, const experiments::TrialOptions& t) {
      return journal::Journal::create(journals[s][static_cast<std::size_t>(t.index)],
                                      {files[s], request.seed, request.trials}, scenarios[s]);
    };
  }
  if (over_ros2) run_over_ros2(request, scenarios, options);
  const experiments::CampaignResult campaign = experiments::run_campaign(scenarios, options);
  return report_campaign(campaign, request.out_dir, request.json, out, err);
}

// `maintbot resume`: rebuilds the journaled trial, replays its completed primitives, restores the
// cell and the executor, runs the rest and reports as `run` would have.
int resume_command(const std::string& path, const std::string& out_dir, bool json,
                   std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  const journal::ResumePoint point = journal::Journal::read(path);
  // The journaled run accepted its model already: geometric errors are warnings here.
  const model::Assembly prior = load_assembly_file(point.context.scenario, true, err);
  const std::unique_ptr<journal::Journal> journal = journal::Journal::resume(path, point, prior);
  spdlog::info("resuming '{}' (seed {}) after {} completed primitives{}", prior.name(),
               point.options.seed, point.resume.done.size(),
               point.interrupted.empty() ? "" : "; interrupted in " + point.interrupted);
  experiments::TrialRecord record =
      experiments::run_trial(prior, point.options, journal.get(), &point.resume);
  report::write_replay(out_dir, record,
                       {prior.name(), experiments::fault_label(point.options.faults)});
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

}  // namespace maintbot::cli::internal
