#include "maintbot/experiments/remote_trial.hpp"

#include <fmt/format.h>

#include <chrono>

#include "maintbot/core/error.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/experiments/trial_guard.hpp"
#include "maintbot/experiments/trial_stages.hpp"
#include "maintbot/experiments/variant.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/fault_injection.hpp"

namespace maintbot::experiments {

std::string remote_trial_unsupported(const TrialOptions& options) {
  if (options.perception != PerceptionMode::kNoiseModel) {
    return "needs --perception noise_model (depth frames do not cross the wire yet)";
  }
  if (!options.faults.empty()) return "cannot inject faults into a cell in another process";
  if (!options.obstacles.empty()) return "has no obstacles";
  return {};
}

namespace {

void check_supported(const TrialOptions& options) {
  if (std::string why = remote_trial_unsupported(options); !why.empty()) {
    throw InputError({}, "a trial over ros2 " + why, "--robot");
  }
}

}  // namespace

struct CellTrial::State {
  State(const model::Assembly& prior_, const TrialOptions& options_)
      : prior(prior_), options(options_), t(prior, options) {}
  model::Assembly prior;
  TrialOptions options;
  internal::TrialContext t;
  std::optional<sim::FaultInjectingRobot> monitored;
};

CellTrial::CellTrial(const model::Assembly& prior, const TrialOptions& options) {
  check_supported(options);
  state_ = std::make_unique<State>(prior, options);
  internal::TrialContext& t = state_->t;
  t.record.index = options.index;
  t.record.seed = options.seed;
  t.world = draw_trial_world(t.prior, t.options);
  internal::build_cell(t);
  (void)internal::survey_and_score(t, false);  // the noise model: scored against the truth only
  state_->monitored.emplace(*t.robot, t.config.faults, sim::TimedFaults{},
                            internal::monitor_limits(t));
}

CellTrial::~CellTrial() = default;

robot::RobotInterface& CellTrial::robot() { return *state_->monitored; }

const std::vector<Pose>& CellTrial::tool_offsets() const { return state_->t.X_KT; }

TrialRecord CellTrial::score() const {
  TrialRecord record;
  record.index = state_->t.record.index;
  record.seed = state_->t.record.seed;
  record.variant = state_->t.record.variant;
  record.perception = state_->t.record.perception;
  record.final_state = internal::check_final_state(state_->t);
  record.safety = internal::safety_record(state_->monitored->safety(), 0.0);
  return record;
}

TrialRecord run_remote_trial(const model::Assembly& prior, const TrialOptions& options,
                             const RemoteCell& cell) {
  check_supported(options);
  const auto wall_start = std::chrono::steady_clock::now();
  internal::TrialContext t(prior, options);
  TrialRecord& record = t.record;
  record.index = options.index;
  record.seed = options.seed;
  const auto finish = [&] {
    record.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return std::move(t.record);
  };
  // World and cell as the cell process has them: the noise model's draw, the planning chain from
  // the same arm file, the cell's tool offsets; the robot is the remote one.
  t.world = draw_trial_world(prior, options);
  record.variant = make_variant(prior, trial_variant(options)).description;
  record.perception = t.world.perception;
  internal::load_arm(t);
  t.profile = execution::make_profile(options.profile);
  t.X_KT = cell.tool_offsets_X_KT;
  t.arm = &cell.robot;
  const auto merge_cell_score = [&] {
    TrialRecord scored = cell.score();
    record.perception = std::move(scored.perception);
    record.safety = scored.safety;
    return std::move(scored.final_state);
  };
  if (!internal::form_belief(t, false)) {
    (void)merge_cell_score();
    return finish();
  }
  const planning::TaskPlan plan = execution::plan_task(prior, t.seen, t.planner);
  record.planning_time_ms = plan.planning_time_ms;
  if (!internal::record_plan(prior, plan, record)) {
    (void)merge_cell_score();
    return finish();
  }
  if (!options.execute) {
    record.success = true;
    record.reason = "not executed";
    (void)merge_cell_score();
    return finish();
  }
  record.lower_bound = internal::bound_task(t, plan, cell.robot);
  // The trial guard as in-process: a run stuck on the wire's far side ends on the robot's clock.
  TrialGuardRobot guarded(cell.robot, options.guard);
  execution::TaskRun task(prior, plan, guarded, internal::task_options(t));
  skills::ApObserver disassembly, assembly;
  guard_progress(disassembly, guarded);
  guard_progress(assembly, guarded);
  task.set_observers(disassembly, assembly);
  // No re-localization: the in-process stand-in reads the truth, which stays in the cell.
  const std::shared_ptr<execution::TransferPlanner> transfers = internal::transfer_planner(t);
  if (transfers) {
    (void)transfers->sync_world(prior, task.world());
    task.executor().set_transfer_planner(transfers);
  }
  execution::TaskResult run;
  try {
    run = task.run();
  } catch (const DeviceError& e) {
    record.success = false;
    record.failure_cause = "device";
    record.reason = fmt::format("run: {}", e.what());
    return finish();
  } catch (const TrialGuardError& e) {
    // The cell is still there: its score says where the run left the parts.
    record.success = false;
    record.failure_cause = "device";
    record.reason = fmt::format("run: {}", e.what());
    record.final_state = merge_cell_score();
    return finish();
  }
  internal::add_events(prior, run.disassembly, record);
  internal::add_events(prior, run.assembly, record);
  internal::score_run(t, run, transfers.get(), 0.0, merge_cell_score());
  internal::charge_compute(record, run.replanning_ms);
  return finish();
}

}  // namespace maintbot::experiments
