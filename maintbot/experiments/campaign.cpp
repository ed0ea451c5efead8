#include "maintbot/experiments/campaign.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>

#include "maintbot/control/admittance_controller.hpp"
#include "maintbot/control/ibvs_controller.hpp"
#include "maintbot/core/camera.hpp"
#include "maintbot/execution/profile.hpp"
#include "maintbot/experiments/variant.hpp"

namespace maintbot::experiments {
namespace {

// The CPU, and the cluster job when Slurm runs this process (a shard's output says where it ran).
std::string machine_name() {
  std::string name = fmt::format("{} cores", std::thread::hardware_concurrency());
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      name =
          fmt::format("{} ({} cores)", line.substr(colon + 2), std::thread::hardware_concurrency());
      break;
    }
  }
  if (const char* job = std::getenv("SLURM_JOB_ID")) {
    const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
    const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* node = std::getenv("SLURMD_NODENAME");
    name += array != nullptr && task != nullptr
                ? fmt::format(", Slurm job {}_{} (id {})", array, task, job)
                : fmt::format(", Slurm job {}", job);
    name += fmt::format(" on {}", node != nullptr ? node : "?");
  }
  return name;
}

// The campaign's frame and the figures' experiments around its scenarios' metrics.
CampaignResult campaign_result(std::vector<ScenarioMetrics> scenarios,
                               const CampaignOptions& options, bool with_figures) {
  CampaignResult result;
  result.profile = options.profile;
  result.seed = options.seed;
  result.trials_per_scenario = options.trials;
  result.machine = machine_name();
  result.scenarios = std::move(scenarios);
  if (with_figures) {
    result.admittance = admittance_experiment(options.profile);
    result.ibvs = ibvs_experiment(options.profile, options.seed);
  }
  return result;
}

}  // namespace

CampaignResult campaign_of_trials(const std::string& scenario, std::vector<TrialRecord> trials,
                                  const CampaignOptions& options) {
  return campaign_result({aggregate(scenario, std::move(trials))}, options, true);
}

std::string campaign_signature(const std::vector<model::Assembly>& scenarios,
                               const CampaignOptions& options) {
  std::vector<std::string> names;
  for (const model::Assembly& s : scenarios) names.push_back(s.name());
  std::vector<std::string> classes;
  for (const auto& k : options.fault_classes) {
    classes.emplace_back(k ? std::string(to_string(*k)) : std::string("none"));
  }
  std::vector<std::string> scenario_faults;
  for (const auto& f : options.scenario_faults) scenario_faults.push_back(fault_label(f));
  return fmt::format(
      "scenarios={} profile={} seed={} trials={} perception={} transfers={} variant={} "
      "faults={} scenario_faults={} arm={}",
      fmt::join(names, ","), options.profile, options.seed, options.trials,
      to_string(options.perception), to_string(options.transfers),
      options.variant.empty() ? "none" : options.variant, fmt::join(classes, ","),
      fmt::join(scenario_faults, ","), std::filesystem::path(options.arm_mjcf).filename().string());
}

CampaignResult run_campaign(const std::vector<model::Assembly>& scenarios,
                            const CampaignOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Bad input surfaces here, not inside a worker thread.
  for (const model::Assembly& s : scenarios) (void)make_variant(s, options.variant);
  // The trials of one scenario under one fault class.
  const std::vector<std::optional<FaultKind>> classes =
      options.fault_classes.empty() ? std::vector<std::optional<FaultKind>>{std::nullopt}
                                    : options.fault_classes;
  const auto faults_of = [&](std::size_t s, std::size_t k) {
    std::vector<FaultSpec> f =
        s < options.scenario_faults.size() ? options.scenario_faults[s] : std::vector<FaultSpec>{};
    if (classes[k]) f.push_back({*classes[k], {}, {}});
    return f;
  };
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    for (std::size_t k = 0; k < classes.size(); ++k) {
      for (const FaultSpec& f : faults_of(s, k)) {
        if (f.kind == FaultKind::kMissingPart && options.variant.empty()) {
          (void)make_variant(scenarios[s], kMissingPartVariant);
        }
      }
    }
  }
  // Jobs in group-major order (scenario, then fault class), then trial index; the shard takes
  // every count-th of them, so each shard gets a share of every group.
  std::vector<TrialGroup> groups;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    for (std::size_t k = 0; k < classes.size(); ++k) {
      groups.push_back({scenarios[s].name(), fault_label(faults_of(s, k))});
    }
  }
  const int all_jobs = static_cast<int>(groups.size()) * options.trials;
  std::vector<int> jobs;
  for (int job = 0; job < all_jobs; ++job) {
    if (options.shard.holds(job)) jobs.push_back(job);
  }
  const int total = static_cast<int>(jobs.size());
  std::vector<TrialRecord> records(static_cast<std::size_t>(total));
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int done = 0;
  int successes = 0;
  int reused_count = 0;
  // A trial that throws (bad input, a journal that cannot be written) stops the campaign; the
  // first such error is rethrown once the workers have stopped.
  std::exception_ptr error;
  const auto work = [&] {
    for (int n = next++; n < total; n = next++) {
      const int job = jobs[static_cast<std::size_t>(n)];
      const std::size_t group = static_cast<std::size_t>(job / options.trials);
      bool reused = false;
      try {
        const std::size_t s = group / classes.size();
        const std::size_t k = group % classes.size();
        TrialOptions t;
        t.faults = faults_of(s, k);
        t.profile = options.profile;
        t.index = job % options.trials;
        t.seed = options.seed + 1000 * s + static_cast<std::uint64_t>(t.index);
        t.arm_mjcf = options.arm_mjcf;
        t.perception = options.perception;
        t.transfers = options.transfers;
        t.variant = options.variant;
        t.record_replay = options.record_replays;
        std::optional<TrialRecord> earlier =
            options.completed ? options.completed(groups[group], t) : std::nullopt;
        if (earlier) {
          reused = true;
          records[static_cast<std::size_t>(n)] = std::move(*earlier);
        } else if (options.run_trial) {
          records[static_cast<std::size_t>(n)] = options.run_trial(s, t);
        } else {
          const std::unique_ptr<TrialJournal> journal =
              options.journal ? options.journal(s, t) : nullptr;
          records[static_cast<std::size_t>(n)] = run_trial(scenarios[s], t, journal.get());
        }
      } catch (...) {
        const std::lock_guard lock(progress_mutex);
        if (!error) error = std::current_exception();
        next = total;
        return;
      }
      const std::lock_guard lock(progress_mutex);
      ++done;
      const TrialRecord& record = records[static_cast<std::size_t>(n)];
      if (record.success) ++successes;
      if (reused) ++reused_count;
      if (options.on_trial) {
        try {
          options.on_trial(
              {groups[group], record, reused, done, total, successes, reused_count,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
        } catch (...) {
          if (!error) error = std::current_exception();
          next = total;
          return;
        }
      }
      records[static_cast<std::size_t>(n)].replay.reset();
    }
  };
  const int workers =
      std::max(1, options.workers > 0 ? options.workers
                                      : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (int w = 0; w < std::min(workers, std::max(total, 1)); ++w) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  // The groups this run holds trials of, each with its trials in index order.
  std::vector<ScenarioMetrics> metrics;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<TrialRecord> trials;
    for (int n = 0; n < total; ++n) {
      if (static_cast<std::size_t>(jobs[static_cast<std::size_t>(n)] / options.trials) == g) {
        trials.push_back(std::move(records[static_cast<std::size_t>(n)]));
      }
    }
    if (trials.empty()) continue;
    metrics.push_back(aggregate(groups[g].scenario, std::move(trials)));
    metrics.back().fault = groups[g].fault;
  }
  CampaignResult result = campaign_result(std::move(metrics), options, options.shard.index == 0);
  if (options.shard.count > 1) {
    result.shard = ShardInfo{options.shard, groups, campaign_signature(scenarios, options)};
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<AdmittanceResponse> admittance_experiment(const std::string& profile_name) {
  const execution::ExecutionProfile profile = execution::make_profile(profile_name);
  const double T = profile.control_period;
  // The tool presses on a surface 5 mm below it; contact stiffness 5 kN/m (a stiff foam pad on
  // the table, inside the admittance's sampled-data stability bound at 50 Hz, docs/control.md).
  constexpr double kContactStiffness = 5000.0;
  constexpr double kGap = 0.005;
  constexpr double kDuration = 10.0;
  std::vector<AdmittanceResponse> out;
  for (const double F_des : {10.0, 20.0, 30.0}) {
    control::AdmittanceController admittance;
    admittance.configure(profile.controller.admittance, T);
    AdmittanceResponse r;
    r.F_des = F_des;
    double z = 0.0;  // tool position along its z (towards the surface)
    double settled = 0.0;
    int settled_samples = 0;
    for (double t = 0.0; t <= kDuration; t += T) {
      const double F_act = z > kGap ? kContactStiffness * (z - kGap) : 0.0;
      Wrench error = Wrench::Zero();
      error[2] = F_des - F_act;
      const double u = admittance.update(error)[2];
      z += u * T;  // the robot follows the velocity command for one period
      r.t.push_back(t);
      r.force.push_back(F_act);
      r.command.push_back(u);
      if (t > kDuration - 1.0) {
        settled += F_act;
        ++settled_samples;
      }
    }
    r.settled_force = settled / std::max(settled_samples, 1);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<IbvsRun> ibvs_experiment(const std::string& profile_name, std::uint64_t seed) {
  return ibvs_experiment(execution::make_profile(profile_name).controller.ibvs, seed);
}

std::vector<IbvsRun> ibvs_experiment(const control::IbvsParams& params, std::uint64_t seed) {
  control::IbvsController ibvs;
  ibvs.configure(params);
  constexpr double kVisionPeriod = 0.05;  // 20 Hz (section VI-B)
  constexpr double kFocal = 300.0;        // px, the scenarios' camera
  constexpr double kPixelNoise = 0.5;
  // Four markers 0.15 m apart, seen from 0.4 m at the goal (the paper's Fig. 6 set-up).
  const std::vector<Vector3> p_W{
      {0.075, 0.075, 0.0}, {-0.075, 0.075, 0.0}, {-0.075, -0.075, 0.0}, {0.075, -0.075, 0.0}};
  const Pose X_WG = pose_from_xyz_rpy(Vector3(0.0, 0.0, 0.4), Vector3(std::numbers::pi, 0.0, 0.0));
  const std::vector<Vector3> starts{{0.05, 0.0, 0.0},
                                    {0.0, -0.05, 0.0},
                                    {0.0, 0.0, 0.05},
                                    Vector3(1.0, 1.0, -1.0).normalized() * 0.05};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kPixelNoise / kFocal);
  const auto features = [&](const Pose& X_WC, bool noisy) {
    control::FeatureSet f;
    for (const Vector3& p : p_W) {
      const Vector3 c = X_WC.inverse() * p;
      control::PointFeature pf;
      pf.s = project_normalized(c);
      if (noisy) {
        // Two statements: the order of two draws inside one expression is unspecified.
        const double noise_x = noise(rng);
        const double noise_y = noise(rng);
        pf.s += Eigen::Vector2d(noise_x, noise_y);
      }
      pf.depth = c.z();
      f.push_back(pf);
    }
    return f;
  };
  const control::FeatureSet desired = features(X_WG, false);
  std::vector<IbvsRun> out;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    IbvsRun run;
    run.pose = static_cast<int>(k + 1);
    run.start_offset = starts[k];
    Pose X_WC = X_WG;
    X_WC.translation() += starts[k];
    const double duration = 8.0 / params.gain;  // eight time constants
    for (double t = 0.0; t <= duration; t += kVisionPeriod) {
      const control::FeatureSet current = features(X_WC, true);
      Twist V_C;
      (void)ibvs.update(current, desired, V_C);
      // The camera twist (in C) moves the camera for one vision period.
      const Vector3 v_W = X_WC.linear() * V_C.head<3>();
      const Vector3 w_W = X_WC.linear() * V_C.tail<3>();
      X_WC.translation() += v_W * kVisionPeriod;
      if (w_W.norm() > 0.0) {
        X_WC.linear() =
            Eigen::AngleAxisd(w_W.norm() * kVisionPeriod, w_W.normalized()) * X_WC.linear();
      }
      run.t.push_back(t);
      run.path.push_back(X_WC.translation() - X_WG.translation());
      std::vector<Eigen::Vector2d> uv;
      double error = 0.0;
      for (std::size_t i = 0; i < current.count; ++i) {
        const Eigen::Vector2d px = kFocal * current.points[i].s + Eigen::Vector2d(160, 120);
        uv.push_back(px);
        error += kFocal * (current.points[i].s - desired.points[i].s).norm();
      }
      run.features.push_back(uv);
      run.error_px.push_back(error / static_cast<double>(current.count));
    }
    run.final_error = translation_distance(X_WC, X_WG);
    out.push_back(std::move(run));
  }
  return out;
}

}  // namespace maintbot::experiments
