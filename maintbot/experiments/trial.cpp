#include "maintbot/experiments/trial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "maintbot/experiments/profile.hpp"
#include "maintbot/experiments/sim_executor.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::experiments {
namespace {

Pose yaw_and_shift(double dx, double dy, double yaw) {
  return pose_from_xyz_rpy(Vector3(dx, dy, 0.0), Vector3(0.0, 0.0, yaw));
}

void add_events(const model::Assembly& a, const skills::RunResult& run, double t0,
                TrialRecord& record) {
  for (const skills::FailureRecord& f : run.failures) {
    FailureEvent e;
    e.component = f.component ? a.component(*f.component).name : "";
    e.cause = std::string(skills::to_string(f.cause));
    e.signal = std::string(skills::to_string(f.signal));
    e.detail = f.detail;
    e.recovery = f.recovery;
    e.t = f.t - t0;
    record.events.push_back(e);
  }
}

// Feeds the interpreter the journaled results of a resumed trial (checking that it decides the
// recorded primitives), then restores the cell and the executor to where the journal left them
// and hands over to the live executor.
class ResumingExecutor final : public skills::Executor {
 public:
  ResumingExecutor(SimExecutor& live, sim::SimulatedRobot& robot, const TrialResume* resume,
                   TrialJournal* journal)
      : live_(live), robot_(robot), resume_(resume), journal_(journal) {}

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
    }
    if (journal_) journal_->resumed(world);
  }

 private:
  SimExecutor& live_;
  sim::SimulatedRobot& robot_;
  const TrialResume* resume_;
  TrialJournal* journal_;
  TrialStage stage_ = TrialStage::kDisassembly;
  std::size_t next_ = 0;
  bool handed_over_ = false;
};

}  // namespace

std::string_view to_string(TrialStage stage) {
  return stage == TrialStage::kDisassembly ? "disassembly" : "assembly";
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
  // Perception: the work piece localized with noise (stands in for the RGB-D localization).
  world.X_WA_perceived =
      world.X_WA_true * yaw_and_shift(options.localization_noise * normal(rng),
                                      options.localization_noise * normal(rng),
                                      options.localization_angle_noise * normal(rng));
  return world;
}

TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options,
                      TrialJournal* journal, const TrialResume* resume) {
  const auto wall_start = std::chrono::steady_clock::now();
  TrialRecord record;
  record.index = options.index;
  record.seed = options.seed;
  const TrialWorld trial_world = resume ? resume->world : draw_trial_world(prior, options);
  model::AssemblyData truth_data = prior.data();
  truth_data.X_WA = trial_world.X_WA_true;
  const model::Assembly truth(truth_data);
  const sim::CellDescription cell = sim::build_cell(truth, options.arm_mjcf);
  sim::SimConfig config;
  config.seed = options.seed;
  config.faults.force_torque.force_noise_n = options.ft_noise;
  config.faults.force_torque.torque_noise_nm = 0.1 * options.ft_noise;
  config.faults.camera.pixel_noise_px = options.pixel_noise;
  sim::SimulatedRobot robot(cell, config);

  const Pose& X_WA_perceived = trial_world.X_WA_perceived;
  skills::WorldState world = skills::WorldState::nominal(prior, robot.tcp_pose());
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    world.objects[i].X_WC = X_WA_perceived * prior.component(i).X_AC;
    world.objects[i].source = skills::PoseSource::kPerceived;
  }

  // Plan.
  const planning::TaskPlanner planner;
  const planning::TaskPlan plan = planner.plan(prior);
  // A resumed trial reports the planning time of the run it continues.
  record.planning_time_ms = resume ? resume->planning_time_ms : plan.planning_time_ms;
  if (journal) journal->begin({options, trial_world, plan.disassembly, record.planning_time_ms});
  if (!plan.complete()) {
    record.failure_cause = "planning";
    record.reason = planning::describe_blockage(prior, plan);
    if (journal) journal->finished(record);
    return record;
  }

  // Execute.
  std::vector<Pose> X_KT;
  for (const model::Tool& t : prior.tools()) {
    for (const sim::ToolLayout& l : cell.layout.tools) {
      if (l.name == t.name) X_KT.push_back(l.X_KT);
    }
  }
  ExecutionProfile profile = make_profile(options.profile);
  profile.skills.X_WT_home = robot.tcp_pose();
  profile.skills.X_TCam_per_tool = camera_in_tool_frames(robot, X_KT);
  SimExecutor live(prior, robot, profile, X_KT);
  ResumingExecutor executor(live, robot, resume, journal);
  // The journal hears of every primitive that runs live (not of those a resume replays), after
  // the world update and with the checkpoint of the cell and the executor.
  const std::size_t replayed = resume ? resume->done.size() : 0;
  std::size_t seen = 0;
  const auto observer_for = [&](TrialStage stage) {
    skills::ApObserver observer;
    if (journal == nullptr) return observer;
    observer.started = [&, stage](const skills::ApStart& start) {
      if (seen >= replayed) journal->primitive_started(stage, start);
    };
    observer.ended = [&, stage](const skills::ApRecord& ap, const skills::WorldState& w) {
      if (seen++ < replayed) return;
      journal->primitive_ended(stage, ap, w,
                               {robot.snapshot().bytes, live.carried_state(), robot.time_s()});
    };
    return observer;
  };
  const skills::ApObserver dis_observer = observer_for(TrialStage::kDisassembly);
  const skills::ApObserver as_observer = observer_for(TrialStage::kAssembly);
  const skills::Interpreter interpreter(prior, profile.skills);
  const skills::Replanner replanner = [&](const skills::WorldState& w,
                                          const std::vector<std::size_t>& unremovable)
      -> std::optional<planning::Plan> {
    planning::PlanRequest request;
    request.unremovable = unremovable;
    for (std::size_t i = 0; i < w.objects.size(); ++i) {
      if (w.objects[i].status == skills::ObjectStatus::kStored) request.already_removed.push_back(i);
    }
    if (w.robot.mounted_tool) request.current_tool = prior.tools()[*w.robot.mounted_tool].kind;
    const planning::TaskPlan again = planner.plan(prior, {}, request);
    if (again.disassembly.steps.empty()) return std::nullopt;
    return again.disassembly;
  };
  const skills::RunResult dis =
      interpreter.run(plan.disassembly, executor, world, replanner, 0.0, dis_observer);
  add_events(prior, dis, 0.0, record);
  // Assembly: the inverse of what was taken apart.
  planning::Plan removed{planning::PlanSense::kDisassembly, {}};
  for (const planning::PlanStep& s : plan.disassembly.steps) {
    if (world.objects[s.component].status == skills::ObjectStatus::kStored) removed.steps.push_back(s);
  }
  const double t_dis = dis.times.total();
  executor.set_stage(TrialStage::kAssembly);
  const skills::RunResult as =
      interpreter.run(planning::inverse(removed), executor, world, {}, t_dis, as_observer);
  executor.hand_over(world);
  add_events(prior, as, 0.0, record);

  record.times = dis.times;
  record.times += as.times;
  record.t_exe = record.times.total();
  record.mp_count = static_cast<int>(plan.disassembly.steps.size() + removed.steps.size());
  record.ap_count = static_cast<int>(dis.log.size() + as.log.size());

  // Final state against the real assembly.
  bool all_back = true;
  for (std::size_t i = 0; i < prior.components().size(); ++i) {
    const model::Component& c = prior.component(i);
    if (c.is_base()) continue;
    ComponentCheck check;
    check.component = c.name;
    const Pose X_true = robot.component_pose(robot.component_index(c.name));
    const Pose X_goal = truth.X_WC(i);
    check.position_error = translation_distance(X_true, X_goal);
    check.angle_error =
        c.shape.type == model::ShapeType::kCylinder
            ? std::acos(std::clamp(X_true.linear().col(2).dot(X_goal.linear().col(2)), -1.0, 1.0))
            : rotation_angle(X_true, X_goal);
    check.within_tolerance = check.position_error <= options.position_tolerance &&
                             check.angle_error <= options.angle_tolerance;
    all_back = all_back && check.within_tolerance;
    record.final_state.push_back(check);
  }
  record.success = dis.success && as.success && all_back;
  if (!record.success) {
    const auto first_cause = [&](const skills::RunResult& r) -> std::string {
      for (const skills::FailureRecord& f : r.failures) {
        if (f.cause != skills::FailureCause::kNone) return std::string(skills::to_string(f.cause));
      }
      return {};
    };
    record.failure_cause = first_cause(dis);
    if (record.failure_cause.empty()) record.failure_cause = first_cause(as);
    if (record.failure_cause.empty()) record.failure_cause = "sense_and_control";
    record.reason = !dis.success   ? "disassembly: " + dis.reason
                    : !as.success  ? "assembly: " + as.reason
                                   : "a component is not back within tolerance";
  }
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (journal) journal->finished(record);
  return record;
}

}  // namespace maintbot::experiments
