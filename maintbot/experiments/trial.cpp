#include "maintbot/experiments/trial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <tuple>

#include "maintbot/core/error.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/experiments/trial_replay.hpp"
#include "maintbot/experiments/trial_stages.hpp"
#include "maintbot/experiments/variant.hpp"
#include "maintbot/perception/fusion.hpp"
#include "maintbot/sim/fault_injection.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::experiments {

std::string_view to_string(PerceptionMode mode) {
  return mode == PerceptionMode::kRendered ? "rendered" : "noise_model";
}

PerceptionMode parse_perception_mode(std::string_view name) {
  if (name == "rendered") return PerceptionMode::kRendered;
  if (name == "noise_model") return PerceptionMode::kNoiseModel;
  throw InputError(
      {}, "unknown perception '" + std::string(name) + "' (expected rendered or noise_model)",
      std::string(name));
}

namespace {

// Perceived observations from the ground truth with one common pose noise on the work piece
// (the stand-in for perception): what is not in the world is absent, what the variant moved is
// displaced.
std::vector<perception::Observation> noise_model_observations(const model::Assembly& prior,
                                                              const model::Assembly& world,
                                                              const Pose& X_noise) {
  std::vector<perception::Observation> out;
  for (std::size_t i = 0; i < prior.components().size(); ++i) {
    perception::Observation o;
    o.component = i;
    o.name = prior.component(i).name;
    o.X_WC_prior = prior.X_WC(i);
    o.X_WC = o.X_WC_prior;
    const std::optional<std::size_t> j = world.find_component(o.name);
    if (!j) {
      o.status = perception::ComponentStatus::kAbsent;
    } else {
      o.X_WC = world.X_WA() * X_noise * world.component(*j).X_AC;
      // Displaced by the same thresholds as perception's (beyond the prior's uncertainty).
      const perception::LocalizerOptions thresholds;
      const auto [distance, angle] = internal::component_error(
          prior.component(i).shape, world.component(*j).X_AC, prior.component(i).X_AC);
      const bool moved =
          distance > thresholds.displaced_distance || angle > thresholds.displaced_angle;
      o.status =
          moved ? perception::ComponentStatus::kDisplaced : perception::ComponentStatus::kPresent;
    }
    out.push_back(o);
  }
  return out;
}

Pose yaw_and_shift(double dx, double dy, double yaw) {
  return pose_from_xyz_rpy(Vector3(dx, dy, 0.0), Vector3(0.0, 0.0, yaw));
}

// Feeds the interpreter the journaled results of a resumed trial (checking that it decides the
// recorded primitives), then restores the cell and the executor to where the journal left them
// and hands over to the live executor.
class ResumingExecutor final : public skills::Executor {
 public:
  ResumingExecutor(execution::RobotExecutor& live, sim::SimulatedRobot& robot,
                   execution::TransferPlanner* transfers, const TrialResume* resume,
                   TrialJournal* journal)
      : live_(live), robot_(robot), transfers_(transfers), resume_(resume), journal_(journal) {}

  void set_stage(TrialStage stage) { stage_ = stage; }

  skills::ApResult execute(const skills::SkillPrimitive& ap,
                           const skills::WorldState& world) override {
    if (resume_ && next_ < resume_->done.size()) {
      const JournaledPrimitive& p = resume_->done[next_];
      if (p.stage != stage_ || p.name != ap.name || p.kind != ap.kind ||
          p.component != ap.component || p.mp_index != ap.mp_index ||
          p.X_WG.matrix() != ap.hm.X_WG.matrix()) {
        throw ResumeError(fmt::format(
            "primitive {}: the journal recorded '{}' of MP {} in the {} run, the rebuilt trial "
            "decides '{}' of MP {} in the {} run{}",
            next_, p.name, p.mp_index, to_string(p.stage), ap.name, ap.mp_index, to_string(stage_),
            p.name == ap.name ? " with another goal pose" : ""));
      }
      ++next_;
      return p.result;
    }
    hand_over(world);
    return live_.execute(ap, world);
  }

  // Not journaled (a gross survey error comes from an injected fault, and faulted runs are not
  // journaled): while replaying, the interpreter falls back on its own correction.
  std::optional<Pose> look_again(std::size_t component, const skills::WorldState& world) override {
    if (resume_ && next_ < resume_->done.size()) return std::nullopt;
    return live_.look_again(component, world);
  }

  // Once every journaled primitive is replayed: the cell and the executor as they were after the
  // last one. Also called when the trial ends, for a journal that ended with its last primitive.
  void hand_over(const skills::WorldState& world) {
    if (!resume_ || handed_over_) return;
    if (next_ != resume_->done.size()) {
      throw ResumeError(
          fmt::format("the rebuilt trial ended after {} of the {} journaled primitives", next_,
                      resume_->done.size()));
    }
    handed_over_ = true;
    if (!resume_->done.empty()) {
      robot_.restore({resume_->checkpoint.sim});
      live_.restore(resume_->checkpoint.executor);
      if (transfers_) transfers_->restore_queries(resume_->checkpoint.paths);
    }
    if (journal_) journal_->resumed(world);
  }

 private:
  execution::RobotExecutor& live_;
  sim::SimulatedRobot& robot_;
  execution::TransferPlanner* transfers_;
  const TrialResume* resume_;
  TrialJournal* journal_;
  TrialStage stage_ = TrialStage::kDisassembly;
  std::size_t next_ = 0;
  bool handed_over_ = false;
};

}  // namespace

std::string trial_variant(const TrialOptions& options) {
  if (!options.variant.empty()) return options.variant;
  for (const FaultSpec& f : options.faults) {
    if (f.kind == FaultKind::kMissingPart) return std::string(kMissingPartVariant);
  }
  return {};
}

TrialWorld draw_trial_world(const model::Assembly& prior, const TrialOptions& options) {
  std::mt19937_64 rng(options.seed);
  const auto uniform = [&](double half) {
    return std::uniform_real_distribution<double>(-half, half)(rng);
  };
  std::normal_distribution<double> normal(0.0, 1.0);
  TrialWorld world;
  // The real world: the work piece off its CAD prior within the scenario's uncertainty.
  world.X_WA_true = prior.X_WA();
  if (options.randomize) {
    const model::Uncertainty& u = prior.uncertainty();
    world.X_WA_true =
        prior.X_WA() * yaw_and_shift(uniform(u.position), uniform(u.position), uniform(u.rotation));
  }
  // The noise model's localization (drawn with rendered perception too: the same stream).
  const Pose X_noise = yaw_and_shift(options.localization_noise * normal(rng),
                                     options.localization_noise * normal(rng),
                                     options.localization_angle_noise * normal(rng));
  world.X_WA_perceived = world.X_WA_true;
  world.perception.method = std::string(to_string(options.perception));
  if (options.perception == PerceptionMode::kNoiseModel) {
    world.X_WA_perceived = world.X_WA_true * X_noise;
    model::AssemblyData truth_data = prior.data();
    truth_data.X_WA = world.X_WA_true;
    const model::Assembly truth =
        apply_variant(model::Assembly(truth_data), make_variant(prior, trial_variant(options)));
    world.observations = noise_model_observations(prior, truth, X_noise);
  }
  return world;
}

std::string contradicted_contacts(const model::Assembly& prior,
                                  std::span<const perception::Observation> observations) {
  const perception::FusedAssembly fused = perception::fuse(prior, observations);
  if (fused.broken.empty()) return {};
  std::string text = "the observed poses contradict the model:";
  for (const perception::BrokenContact& b : fused.broken) {
    text += fmt::format(" contact '{}' ({} / {}) off by {:.1f} deg;", b.name,
                        prior.component(b.component_a).name, prior.component(b.component_b).name,
                        b.angle_rad * 180.0 / std::numbers::pi);
  }
  text.pop_back();
  return text;
}

namespace {

// Hands the robot's recording to the replay when the trial ends, however it ends.
struct KeepRecording {
  const internal::TrialContext& t;
  TrialReplay* replay;
  ~KeepRecording() {
    if (replay == nullptr) return;
    replay->recording = t.robot->take_recording();
    replay->recording.cell = std::make_shared<const sim::MjcfSource>(t.cell.mjcf);
  }
};

// The journal hears of every primitive that runs live (not of those a resume replays), after the
// world update and with the checkpoint of the cell and the executor; the replay's timeline of
// every primitive.
struct StageObservers {
  skills::ApObserver disassembly;
  skills::ApObserver assembly;
};
StageObservers stage_observers(const internal::TrialContext& t, TrialJournal* journal,
                               std::size_t replayed, std::size_t& ended,
                               const execution::RobotExecutor& live,
                               const execution::TransferPlanner* transfers, TrialReplay* replay) {
  const auto journaling_observer = [&, journal, replayed, transfers](TrialStage stage) {
    skills::ApObserver observer;
    if (journal == nullptr) return observer;
    observer.started = [&ended, journal, replayed, stage](const skills::ApStart& start) {
      if (ended >= replayed) journal->primitive_started(stage, start);
    };
    observer.ended = [&t, &ended, &live, journal, replayed, transfers, stage](
                         const skills::ApRecord& ap, const skills::WorldState& w) {
      if (ended++ < replayed) return;
      journal->primitive_ended(
          stage, ap, w,
          {t.robot->snapshot().bytes, live.carried_state(), t.robot->time_s(),
           transfers ? transfers->queries() : std::vector<execution::PathQuery>{}});
    };
    return observer;
  };
  const auto observer_for = [&](TrialStage stage) {
    skills::ApObserver observer = journaling_observer(stage);
    if (replay == nullptr) return observer;
    return timeline_observer(t.prior, *t.robot, std::string(to_string(stage)), *replay,
                             std::move(observer));
  };
  return {observer_for(TrialStage::kDisassembly), observer_for(TrialStage::kAssembly)};
}

// A simulation that went unstable (sim::SimulatedRobot's guard) or a run the trial guard found
// stuck ends the trial as a device failure with the reason, in the stage it happened.
void end_unstable(TrialRecord& record, const std::runtime_error& e, std::string_view stage) {
  record.success = false;
  record.failure_cause = "device";
  record.reason = fmt::format("{}: {}", stage, e.what());
}

// Wall time, simulated time and rendering of the trial so far.
void record_clocks(TrialRecord& record, const sim::SimulatedRobot& robot,
                   std::chrono::steady_clock::time_point wall_start) {
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  record.sim_time_s = robot.time_s();
  record.render_wall_s = robot.render_wall_s();
  record.frames_rendered = robot.frames_rendered();
}

// The stages in order: world, cell, survey, belief, plan, faults, run, score.
TrialRecord run_trial_into(const model::Assembly& prior, const TrialOptions& options,
                           TrialJournal* journal, const TrialResume* resume, TrialReplay* replay) {
  const auto wall_start = std::chrono::steady_clock::now();
  internal::TrialContext t(prior, options);
  t.record.index = options.index;
  t.record.seed = options.seed;
  TrialRecord& record = t.record;
  // World.
  t.world = resume ? resume->world : draw_trial_world(prior, options);
  // Cell.
  internal::build_cell(t);
  if (replay != nullptr) t.robot->start_recording();
  const KeepRecording keep_recording{t, replay};
  sim::SimulatedRobot& robot = *t.robot;
  // Survey and belief. A resumed trial has what perception decided from the journal; it takes
  // the survey's views again (deterministic: the same motion, frames and map) but does not
  // localize.
  try {
    if (!internal::survey_and_score(t, resume != nullptr)) return std::move(t.record);
  } catch (const sim::SimulationError& e) {
    end_unstable(record, e, "survey");
    return std::move(t.record);
  }
  const double perception_motion_s = record.perception.motion_time_s;
  if (!internal::form_belief(t, resume != nullptr)) return std::move(t.record);

  // Plan.
  const planning::TaskPlan plan = execution::plan_task(prior, t.seen, t.planner);
  // A resumed trial reports the planning time of the run it continues.
  record.planning_time_ms = resume ? resume->planning_time_ms : plan.planning_time_ms;
  if (journal) journal->begin({options, t.world, plan.disassembly, record.planning_time_ms});
  if (!internal::record_plan(prior, plan, record)) {
    if (journal) journal->finished(record);
    return std::move(t.record);
  }
  if (!options.execute) {
    record.success = true;
    record.reason = "not executed";
    return std::move(t.record);
  }

  // Faults (issue 9): where and when they strike, decided on the plan; the cell's physical ones
  // switch on now, the timed ones come through the injecting robot, which also runs the safety
  // monitor in every simulated step (with or without faults).
  const double t_exec0 = robot.time_s();
  if (replay != nullptr) {
    replay->t_execution_start = t_exec0;
    if (t_exec0 > 0.0) {
      replay->timeline.push_back({0.0, t_exec0, "survey", "survey", "", "", "path", "", "success"});
    }
  }
  internal::FaultSetup faults =
      internal::setup_faults(prior, plan.disassembly, options.faults, t.config.faults, t_exec0,
                             options.seed, record.variant);
  if (!options.faults.empty()) robot.set_faults(faults.sim);
  if (faults.localization_error) {
    for (skills::ObjectState& o : t.belief->objects) {
      if (o.status != skills::ObjectStatus::kAbsent) o.X_WC = faults.X_error * o.X_WC;
    }
    faults.timed.X_rgbd_error = faults.X_error;  // the run's own looks see it too
  }
  sim::FaultInjectingRobot monitored(robot, faults.sim, faults.timed, internal::monitor_limits(t));
  TrialGuardRobot guarded(monitored, options.guard);

  // Bound (issue 21): the least time physics allows this plan, from where the arm stands now.
  record.lower_bound = internal::bound_task(t, plan, robot);

  // Run: the task through the interpreter and the executor on the monitored robot.
  execution::TaskRun task(prior, plan, guarded, internal::task_options(t));
  execution::RobotExecutor& live = task.executor();
  live.set_relocalization(internal::relocalization_options(t));
  const std::shared_ptr<execution::TransferPlanner> transfers = internal::transfer_planner(t);
  if (transfers) {
    // The map shows the world perception saw; the run's changes reach it before each query.
    (void)transfers->sync_world(prior, task.world());
    live.set_transfer_planner(transfers);
  }
  ResumingExecutor executor(live, robot, transfers.get(), resume, journal);
  std::size_t ended = 0;
  StageObservers observers = stage_observers(t, journal, resume ? resume->done.size() : 0, ended,
                                             live, transfers.get(), replay);
  guard_progress(observers.disassembly, guarded);
  guard_progress(observers.assembly, guarded);
  task.set_observers(observers.disassembly, observers.assembly,
                     [&executor](TrialStage stage) { executor.set_stage(stage); });
  execution::TaskResult run;
  try {
    run = task.run(&executor);
  } catch (const std::runtime_error& e) {
    // The simulation went unstable or the trial guard found the run stuck.
    if (dynamic_cast<const sim::SimulationError*>(&e) == nullptr &&
        dynamic_cast<const TrialGuardError*>(&e) == nullptr) {
      throw;
    }
    end_unstable(record, e, "run");
    record_clocks(record, robot, wall_start);
    if (journal) journal->finished(record);
    return std::move(t.record);
  }
  executor.hand_over(task.world());
  internal::add_events(prior, run.disassembly, record);
  internal::add_events(prior, run.assembly, record);

  // Score.
  internal::score_run(t, run, transfers.get(), perception_motion_s, internal::check_final_state(t));
  internal::score_faults(t, run, faults, monitored, live, plan, t_exec0);
  for (const execution::RobotExecutor::Relocalization& l : live.relocalizations()) {
    record.perception.looks.push_back({l.t - t_exec0, prior.component(l.component).name, l.reason,
                                       l.frames, l.motion_s, l.compute_ms, l.status,
                                       l.inlier_fraction});
  }
  internal::charge_compute(record, run.replanning_ms);
  record_clocks(record, robot, wall_start);
  if (journal) journal->finished(record);
  return std::move(t.record);
}

}  // namespace

TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options,
                      TrialJournal* journal, const TrialResume* resume) {
  if (!options.record_replay) return run_trial_into(prior, options, journal, resume, nullptr);
  auto replay = std::make_shared<TrialReplay>();
  TrialRecord record = run_trial_into(prior, options, journal, resume, replay.get());
  for (const FailureEvent& e : record.events) {
    replay->events.push_back(
        {replay->t_execution_start + e.t, e.component, e.cause, e.signal, e.detail, e.recovery});
  }
  record.replay = std::move(replay);
  return record;
}

}  // namespace maintbot::experiments
