// A campaign: every scenario × N trials, run in parallel on the available cores, aggregated into
// Table II, plus the controller experiments behind the paper's Fig. 7 and Fig. 8.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/control/ibvs_controller.hpp"
#include "maintbot/experiments/campaign_result.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::experiments {

// One finished trial of a campaign, for progress displays and checkpoints.
struct TrialDone {
  const TrialGroup& group;
  const TrialRecord& record;
  bool reused = false;     // found by CampaignOptions::completed, not run now
  int done = 0;            // trials finished so far in this run (or shard), this one included
  int total = 0;           // trials of this run (or shard)
  int successes = 0;       // of `done`
  int reused_count = 0;    // of `done`, found by `completed` rather than run
  double elapsed_s = 0.0;  // wall time since the campaign started
};

struct CampaignOptions {
  std::string profile = "fast";
  std::uint64_t seed = 1;
  int trials = 5;
  int workers = 0;  // 0: one per core
  PerceptionMode perception = PerceptionMode::kRendered;
  execution::TransferMethod transfers = execution::TransferMethod::kSampling;
  std::string variant;  // make_variant name
  // Fault classes (issue 9), each run in its own trials with the same seeds (nullopt: the
  // fault-free baseline). Empty: one run per scenario with its scenario faults only.
  std::vector<std::optional<FaultKind>> fault_classes;
  // Per scenario (same order, may be empty): the faults of its `faults:` section, injected in
  // every trial of that scenario.
  std::vector<std::vector<FaultSpec>> scenario_faults;
  std::string arm_mjcf;
  // Run only this slice of the trials (issue 23); the default 0/1 is the whole campaign.
  Shard shard;
  // Record every trial for its replay (issue 22). The replay reaches on_trial with its record
  // and is dropped from the campaign's result after it (a campaign of hundreds of trials would
  // otherwise hold gigabytes of recordings): on_trial writes it out.
  bool record_replays = false;
  // Called after every finished trial (also one found by `completed`), from the worker threads
  // but never two at once.
  std::function<void(const TrialDone&)> on_trial;
  // Gives a trial's record when it finished in an earlier run of this campaign (a resumed
  // shard); it is then not run again. Null or nullopt: run it. Called from the worker threads.
  std::function<std::optional<TrialRecord>(const TrialGroup& group, const TrialOptions& trial)>
      completed;
  // Gives a trial its journal (the scenario's index, the trial's options), or null for none.
  // Called from the worker threads; a journal serves one trial.
  std::function<std::unique_ptr<TrialJournal>(std::size_t scenario, const TrialOptions& trial)>
      journal;
  // Runs a trial somewhere else than on an in-process cell (a cell served over ROS 2,
  // remote_trial.hpp); null: run_trial. Called from the worker threads.
  std::function<TrialRecord(std::size_t scenario, const TrialOptions& trial)> run_trial;
};

// Everything that decides a campaign's trials besides its scenarios' models, in one canonical
// line: shards of one campaign carry the same signature.
[[nodiscard]] std::string campaign_signature(const std::vector<model::Assembly>& scenarios,
                                             const CampaignOptions& options);

// Runs the campaign's trials (only the shard's, when options.shard is not 0/1), in parallel.
// A shard's result carries its ShardInfo; the figures are measured by shard 0 only.
[[nodiscard]] CampaignResult run_campaign(const std::vector<model::Assembly>& scenarios,
                                          const CampaignOptions& options);

// What run_campaign reports for one scenario's trials run elsewhere (a resumed trial): their
// Table II row and the figures' experiments. `wall_time_s` is left to the caller.
[[nodiscard]] CampaignResult campaign_of_trials(const std::string& scenario,
                                                std::vector<TrialRecord> trials,
                                                const CampaignOptions& options);

// Fig. 7: admittance control of tool z against a stiff contact (spring environment) for
// F_des ∈ {10, 20, 30} N at the profile's controller rate.
[[nodiscard]] std::vector<AdmittanceResponse> admittance_experiment(const std::string& profile);

// Fig. 8: IBVS of a camera over four point features from four start poses 0.05 m off the goal,
// with the profile's gain and the 20 Hz vision rate, 0.5 px image noise.
[[nodiscard]] std::vector<IbvsRun> ibvs_experiment(const std::string& profile, std::uint64_t seed);
// The same with the IBVS law's parameters given (servoing for 8/gain seconds).
[[nodiscard]] std::vector<IbvsRun> ibvs_experiment(const control::IbvsParams& params,
                                                   std::uint64_t seed);

}  // namespace maintbot::experiments
