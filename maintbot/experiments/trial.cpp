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
#include "maintbot/experiments/fault_setup.hpp"
#include "maintbot/execution/profile.hpp"
#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/experiments/survey.hpp"
#include "maintbot/experiments/trial_replay.hpp"
#include "maintbot/experiments/variant.hpp"
#include "maintbot/perception/fusion.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/fault_injection.hpp"
#include "maintbot/sim/simulated_robot.hpp"
#include "maintbot/skills/interpreter.hpp"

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

// Position and angle between two poses of a component (a cylinder's axis direction only: its
// turn about the axis is neither observable nor relevant).
std::pair<double, double> component_error(const model::Shape& shape, const Pose& X_a,
                                          const Pose& X_b) {
  const double angle =
      shape.type == model::ShapeType::kCylinder
          ? std::acos(std::clamp(X_a.linear().col(2).dot(X_b.linear().col(2)), -1.0, 1.0))
          : rotation_angle(X_a, X_b);
  return {translation_distance(X_a, X_b), angle};
}

// The world with boxes no model knows standing in it (static, like the machine's base).
model::Assembly with_obstacles(const model::Assembly& world, const std::vector<execution::KnownBox>& boxes) {
  if (boxes.empty()) return world;
  model::AssemblyData d = world.data();
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    model::Component box;
    box.name = fmt::format("obstacle_{}", k + 1);
    box.kind = model::ComponentKind::kBase;
    box.mass = 1.0;
    box.shape.type = model::ShapeType::kBox;
    box.shape.box_size = boxes[k].size;
    box.X_AC = d.X_WA.inverse() * boxes[k].X_WB;
    d.components.push_back(box);
  }
  return model::Assembly(d);
}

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
      const auto [distance, angle] = component_error(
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
  ResumingExecutor(execution::RobotExecutor& live, sim::SimulatedRobot& robot, execution::TransferPlanner* transfers,
                   const TrialResume* resume, TrialJournal* journal)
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
  sim::SimulatedRobot& robot;
  const sim::CellDescription& cell;
  TrialReplay* replay;
  ~KeepRecording() {
    if (replay == nullptr) return;
    replay->recording = robot.take_recording();
    replay->recording.cell = std::make_shared<const sim::MjcfSource>(cell.mjcf);
  }
};

TrialRecord run_trial_into(const model::Assembly& prior, const TrialOptions& options,
                           TrialJournal* journal, const TrialResume* resume, TrialReplay* replay) {
  const auto wall_start = std::chrono::steady_clock::now();
  TrialRecord record;
  record.index = options.index;
  record.seed = options.seed;
  TrialWorld trial_world = resume ? resume->world : draw_trial_world(prior, options);
  // The real world: the drawn pose and the variant's deviations beyond the prior's uncertainty.
  model::AssemblyData truth_data = prior.data();
  truth_data.X_WA = trial_world.X_WA_true;
  const ScenarioVariant variant = make_variant(prior, trial_variant(options));
  record.variant = variant.description;
  const model::Assembly truth = apply_variant(model::Assembly(truth_data), variant);
  const sim::CellDescription cell =
      sim::build_cell(with_obstacles(truth, options.obstacles), options.arm_mjcf);
  sim::SimConfig config;
  config.seed = options.seed;
  config.faults.force_torque.force_noise_n = options.ft_noise;
  config.faults.force_torque.torque_noise_nm = 0.1 * options.ft_noise;
  config.faults.camera.pixel_noise_px = options.pixel_noise;
  sim::SimulatedRobot robot(cell, config);
  if (replay != nullptr) robot.start_recording();
  const KeepRecording keep_recording{robot, cell, replay};
  const robot::SerialChain chain = sim::load_arm_kinematics(options.arm_mjcf);
  execution::ExecutionProfile profile = execution::make_profile(options.profile);

  // Perception: the survey's views build the map for the transfers and localize the
  // components. A resumed trial has what perception decided from the journal; it takes the
  // survey's views again (deterministic: the same motion, frames and map) but does not localize.
  std::shared_ptr<perception::VoxelMap> map;
  if (options.perception == PerceptionMode::kRendered) {
    SurveyOptions survey_options;
    survey_options.depth_noise_m = options.depth_noise;
    survey_options.seed = options.seed;
    survey_options.joint_speed = std::min(1.0, profile.controller.position.max_angular_velocity);
    survey_options.localize = resume == nullptr;
    const SurveyResult surveyed = survey(robot, chain, prior, plan_survey(prior), survey_options);
    if (!surveyed.failure.empty()) {
      record.perception = trial_world.perception;
      record.failure_cause = "sense_and_control";
      record.reason = "perception: " + surveyed.failure;
      return record;
    }
    map = surveyed.map;
    if (!resume) {
      trial_world.observations = surveyed.observations;
      trial_world.perception.frames = static_cast<int>(surveyed.frames);
      trial_world.perception.coverage = surveyed.coverage;
      trial_world.perception.motion_time_s = surveyed.motion_time_s;
      trial_world.perception.compute_ms = surveyed.compute_ms;
      trial_world.perception.localization_ms = surveyed.localization_ms;
    }
  }
  const std::vector<perception::Observation>& observations = trial_world.observations;
  record.perception = trial_world.perception;
  record.perception.components.clear();
  const double perception_motion_s = record.perception.motion_time_s;
  // What perception got wrong about each component it found (its pose against the truth): a
  // re-localization after a failure repeats that error on the component's pose of the moment.
  std::vector<std::optional<std::pair<Vector3, Rotation>>> perception_error(
      prior.components().size());
  // Against the simulator's ground truth.
  for (const perception::Observation& o : observations) {
    ComponentPerception c;
    c.component = o.name;
    c.status = std::string(perception::to_string(o.status));
    c.in_world = truth.find_component(o.name).has_value();
    if (c.in_world) {
      const Pose X_true = robot.truth().component_pose(robot.truth().component_index(o.name));
      if (o.status == perception::ComponentStatus::kPresent ||
          o.status == perception::ComponentStatus::kDisplaced) {
        // A cylinder's turn about its axis is not observed: only its position error counts.
        const bool cylinder = prior.component(o.component).shape.type == model::ShapeType::kCylinder;
        perception_error[o.component] = std::make_pair(
            Vector3(o.X_WC.translation() - X_true.translation()),
            cylinder ? Rotation(Rotation::Identity())
                     : Rotation(X_true.linear().transpose() * o.X_WC.linear()));
      }
      std::tie(c.position_error, c.angle_error) =
          component_error(prior.component(o.component).shape, o.X_WC, X_true);
      const bool found = o.status == perception::ComponentStatus::kPresent ||
                         o.status == perception::ComponentStatus::kDisplaced;
      if (found && !prior.component(o.component).is_base()) {
        record.perception.max_position_error =
            std::max(record.perception.max_position_error, c.position_error);
        record.perception.max_angle_error =
            std::max(record.perception.max_angle_error, c.angle_error);
      }
    }
    record.perception.components.push_back(c);
  }

  // The interpreter works on the perceived poses, the planner on the deviations. The planner
  // keeps the present components at their prior poses, so a displaced one is handed over
  // relative to the perceived base (the work piece's own offset within its uncertainty would
  // otherwise break its contacts with neighbours at their prior poses).
  Pose X_correction = Pose::Identity();
  for (const perception::Observation& o : observations) {
    const bool found = o.status == perception::ComponentStatus::kPresent ||
                       o.status == perception::ComponentStatus::kDisplaced;
    if (found && prior.component(o.component).is_base()) {
      X_correction = o.X_WC * o.X_WC_prior.inverse();
      break;
    }
  }
  if (options.perception == PerceptionMode::kRendered && !resume) {
    trial_world.X_WA_perceived = X_correction * prior.X_WA();
  }
  skills::WorldState world = skills::WorldState::nominal(prior, robot.tcp_pose());
  planning::Observations seen;
  for (const perception::Observation& o : observations) {
    skills::ObjectState& object = world.objects[o.component];
    switch (o.status) {
      case perception::ComponentStatus::kAbsent:
        if (prior.component(o.component).is_base()) break;  // a failed view, not a gone machine
        object.status = skills::ObjectStatus::kAbsent;
        seen.absent.push_back(o.component);
        break;
      case perception::ComponentStatus::kDisplaced:
        seen.displaced.push_back({o.component, X_correction.inverse() * o.X_WC});
        [[fallthrough]];
      case perception::ComponentStatus::kPresent:
        object.X_WC = o.X_WC;
        object.source = skills::PoseSource::kPerceived;
        break;
      case perception::ComponentStatus::kUnobserved:
        break;  // the prior stands
    }
  }

  // A component seen where its contacts cannot hold (a screw tilted in its thread) is a world
  // the relational model cannot describe: the trial ends there as a planning outcome that names
  // it, rather than planning on contacts the observation contradicts.
  if (std::string contradiction = contradicted_contacts(prior, observations);
      !contradiction.empty()) {
    record.failure_cause = "planning";
    record.reason = "perception: " + std::move(contradiction);
    return record;
  }

  // Plan. Perceived poses carry millimetres of error: axes that close are one line (the model's
  // own 0.1 mm tolerance would turn a perceived bore and its screw's thread into two).
  planning::PlannerOptions planner_options;
  planner_options.tolerances.coaxial_m = 0.003;
  const planning::TaskPlanner planner(planner_options);
  const planning::TaskPlan plan = planner.plan(prior, seen);
  // A resumed trial reports the planning time of the run it continues.
  record.planning_time_ms = resume ? resume->planning_time_ms : plan.planning_time_ms;
  if (journal) journal->begin({options, trial_world, plan.disassembly, record.planning_time_ms});
  for (const planning::PlanStep& s : plan.disassembly.steps) {
    if (record.plan.empty() || record.plan.back() != prior.component(s.component).name) {
      record.plan.push_back(prior.component(s.component).name);
    }
  }
  if (!plan.complete()) {
    record.failure_cause = "planning";
    record.reason = planning::describe_blockage(prior, plan);
    if (journal) journal->finished(record);
    return record;
  }
  if (!options.execute) {
    record.success = true;
    record.reason = "not executed";
    return record;
  }

  // Execute.
  std::vector<Pose> X_KT;
  for (const model::Tool& t : prior.tools()) {
    for (const sim::ToolLayout& l : cell.layout.tools) {
      if (l.name == t.name) X_KT.push_back(l.X_KT);
    }
  }
  profile.skills.X_WT_home = robot.tcp_pose();
  profile.skills.X_TCam_per_tool = execution::camera_in_tool_frames(robot, X_KT);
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
      internal::setup_faults(prior, plan.disassembly, options.faults, config.faults, t_exec0,
                             options.seed, record.variant);
  if (!options.faults.empty()) robot.set_faults(faults.sim);
  if (faults.localization_error) {
    for (skills::ObjectState& o : world.objects) {
      if (o.status != skills::ObjectStatus::kAbsent) o.X_WC = faults.X_error * o.X_WC;
    }
  }
  control::SafetyMonitorLimits monitor_limits;
  monitor_limits.max_contact_force = profile.controller.safety.max_contact_force;
  monitor_limits.max_data_age = profile.controller.safety.max_wrench_age;
  monitor_limits.joints = profile.controller.joints;
  sim::FaultInjectingRobot monitored(robot, faults.sim, faults.timed, monitor_limits);
  execution::RobotExecutor live(prior, monitored, profile, X_KT);
  // Re-localization after a lost servo or grasp: a stand-in for looking again, as accurate as
  // this trial's perception was for the component (its survey error repeated on the pose of the
  // moment); a component perception never found gets the noise model's draw, seeded by the
  // moment so a replay agrees.
  live.set_relocalizer([&](std::size_t c) -> std::optional<Pose> {
    const std::string& name = prior.component(c).name;
    if (!truth.find_component(name)) return std::nullopt;
    Pose X = robot.truth().component_pose(robot.truth().component_index(name));
    if (perception_error[c]) {
      X.translation() += perception_error[c]->first;
      X.linear() = X.linear() * perception_error[c]->second;
      return X;
    }
    std::mt19937_64 rng(options.seed * 1000003ULL +
                        static_cast<std::uint64_t>(std::llround(robot.time_s() * 1000.0)) + c);
    std::normal_distribution<double> normal(0.0, 1.0);
    X.translation().x() += options.localization_noise * normal(rng);
    X.translation().y() += options.localization_noise * normal(rng);
    X.linear() = Eigen::AngleAxisd(options.localization_angle_noise * normal(rng), Vector3::UnitZ())
                     .toRotationMatrix() *
                 X.linear();
    return X;
  });
  std::shared_ptr<execution::TransferPlanner> transfers;
  if (options.transfers != execution::TransferMethod::kStraight) {
    // The rack slots are modelled exactly (their tools come and go), not by the map's stale view.
    if (map) {
      for (std::size_t t = 0; t < prior.tools().size(); ++t) {
        map->clear(execution::bounds_of(execution::parked_tool_box(prior.tools()[t], X_KT[t]), 0.015));
      }
    }
    execution::TransferPlannerOptions transfer_options;
    transfer_options.method = options.transfers;
    transfer_options.path.velocity_scale =
        std::min(1.0, profile.controller.position.max_angular_velocity) /
        chain.limits().velocity.maxCoeff();
    transfer_options.path.seed = options.seed;
    transfers = std::make_shared<execution::TransferPlanner>(chain, map, transfer_options);
    // The map shows the world perception saw; the run's changes reach it before each query.
    (void)transfers->sync_world(prior, world);
    live.set_transfer_planner(transfers);
  }
  ResumingExecutor executor(live, robot, transfers.get(), resume, journal);
  // The journal hears of every primitive that runs live (not of those a resume replays), after
  // the world update and with the checkpoint of the cell and the executor.
  const std::size_t replayed = resume ? resume->done.size() : 0;
  std::size_t ended = 0;
  const auto journaling_observer = [&](TrialStage stage) {
    skills::ApObserver observer;
    if (journal == nullptr) return observer;
    observer.started = [&, stage](const skills::ApStart& start) {
      if (ended >= replayed) journal->primitive_started(stage, start);
    };
    observer.ended = [&, stage](const skills::ApRecord& ap, const skills::WorldState& w) {
      if (ended++ < replayed) return;
      journal->primitive_ended(
          stage, ap, w,
          {robot.snapshot().bytes, live.carried_state(), robot.time_s(),
           transfers ? transfers->queries() : std::vector<execution::PathQuery>{}});
    };
    return observer;
  };
  const auto observer_for = [&](TrialStage stage) {
    skills::ApObserver observer = journaling_observer(stage);
    if (replay == nullptr) return observer;
    return timeline_observer(prior, robot, std::string(to_string(stage)), *replay,
                             std::move(observer));
  };
  const skills::ApObserver dis_observer = observer_for(TrialStage::kDisassembly);
  const skills::ApObserver as_observer = observer_for(TrialStage::kAssembly);
  // Assembly puts each part back where it was found: the interpreter places a part relative to
  // its partner as its model has them, so a displaced one must be at its observed pose there,
  // and what sits in it (a hose in its port, a screw in its bore, found present) moves with it
  // (fused without dropping anything, the indices stay the prior's; contacts the displacement
  // breaks, as with a missing screw's bore, leave the model).
  std::vector<perception::Observation> as_found;
  const auto move_in_model = [&](std::size_t c, const Pose& X_WC) {
    perception::Observation o;
    o.component = c;
    o.status = perception::ComponentStatus::kDisplaced;
    o.X_WC = X_WC;
    as_found.push_back(o);
  };
  const auto observed_apart = [&](std::size_t c) {
    return std::count(seen.absent.begin(), seen.absent.end(), c) > 0 ||
           std::any_of(seen.displaced.begin(), seen.displaced.end(),
                       [&](const auto& d) { return d.component == c; });
  };
  for (const auto& [c, X_WC] : seen.displaced) {
    move_in_model(c, X_WC);
    const Pose X_delta = X_WC * prior.X_WC(c).inverse();
    for (const std::size_t k : prior.contacts_of(c)) {
      const model::Contact& contact = prior.contact(k);
      const std::size_t rider = contact.other(c);
      const bool axial = contact.type == model::ContactType::kConcentric ||
                         contact.type == model::ContactType::kScrewed;
      if (axial && !prior.component(rider).is_base() && !observed_apart(rider)) {
        move_in_model(rider, X_delta * prior.X_WC(rider));
      }
    }
  }
  const model::Assembly found_model(perception::fuse(prior, as_found).data);
  const skills::Interpreter interpreter(found_model, profile.skills);
  const skills::Replanner replanner = [&](const skills::WorldState& w,
                                          const std::vector<std::size_t>& unremovable)
      -> std::optional<planning::Plan> {
    planning::PlanRequest request;
    request.unremovable = unremovable;
    for (std::size_t i = 0; i < w.objects.size(); ++i) {
      if (w.objects[i].status == skills::ObjectStatus::kStored) request.already_removed.push_back(i);
    }
    if (w.robot.mounted_tool) request.current_tool = prior.tools()[*w.robot.mounted_tool].kind;
    const planning::TaskPlan again = planner.plan(prior, seen, request);
    if (again.disassembly.steps.empty()) return std::nullopt;
    return again.disassembly;
  };
  // The assembly starts with the part taken off last, with the tool that took it off: it stays
  // on the flange between the two.
  const std::optional<model::ToolKind> last_tool =
      plan.disassembly.steps.empty() ? std::nullopt
                                     : std::optional(plan.disassembly.steps.back().tool);
  const skills::RunResult dis =
      interpreter.run(plan.disassembly, executor, world, replanner, 0.0, dis_observer, last_tool);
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
  record.times.path += perception_motion_s;  // moving between views is position-controlled
  record.t_exe = record.times.total();
  record.mp_count = static_cast<int>(plan.disassembly.steps.size() + removed.steps.size());
  record.ap_count = static_cast<int>(dis.log.size() + as.log.size());
  if (transfers) {
    record.paths.method = std::string(to_string(options.transfers));
    for (const execution::PathQuery& q : transfers->queries()) {
      ++record.paths.queries;
      if (!q.success) ++record.paths.failures;
      record.paths.t_plan_ms += q.planning_time_ms;
      record.paths.query_ms.push_back(q.planning_time_ms);
    }
  } else {
    record.paths.method = "straight";
  }

  // Final state against the real assembly.
  bool all_back = true;
  for (std::size_t i = 0; i < prior.components().size(); ++i) {
    const model::Component& c = prior.component(i);
    const std::optional<std::size_t> in_world = truth.find_component(c.name);
    if (c.is_base() || !in_world) continue;  // what is not there cannot come back
    ComponentCheck check;
    check.component = c.name;
    const Pose X_true = robot.truth().component_pose(robot.truth().component_index(c.name));
    std::tie(check.position_error, check.angle_error) =
        component_error(c.shape, X_true, truth.X_WC(*in_world));
    check.within_tolerance = check.position_error <= options.position_tolerance &&
                             check.angle_error <= options.angle_tolerance;
    all_back = all_back && check.within_tolerance;
    record.final_state.push_back(check);
  }
  record.success = dis.success && as.success && all_back;

  // What the faults did and what the safety monitor saw.
  internal::FaultEvidence evidence;
  evidence.t0 = t_exec0;
  evidence.injected = monitored.events();
  evidence.events = record.events;
  for (const std::size_t c : dis.unremovable)
    evidence.unremovable.push_back(prior.component(c).name);
  for (const planning::PlanStep& s : plan.disassembly.steps) {
    const std::string& name = prior.component(s.component).name;
    const bool came_out =
        std::any_of(removed.steps.begin(), removed.steps.end(),
                    [&](const planning::PlanStep& r) { return r.component == s.component; });
    if (!came_out && std::find(evidence.not_removed.begin(), evidence.not_removed.end(), name) ==
                         evidence.not_removed.end()) {
      evidence.not_removed.push_back(name);
    }
  }
  record.not_removed = evidence.not_removed;
  evidence.perceived = record.perception.components;
  evidence.spikes_rejected = live.spikes_rejected();
  evidence.first_spike_t = live.first_spike_t();
  record.ft_spikes_rejected = evidence.spikes_rejected;
  const control::SafetyReport& safety = monitored.safety();
  record.safety.cycles = safety.cycles;
  using Inv = control::SafetyInvariant;
  const auto count = [&](Inv i) { return safety.violations[static_cast<std::size_t>(i)]; };
  record.safety.contact_force = count(Inv::kContactForce);
  record.safety.joint_position = count(Inv::kJointPosition);
  record.safety.joint_velocity = count(Inv::kJointVelocity);
  record.safety.non_finite_command = count(Inv::kNonFiniteCommand);
  record.safety.stale_not_stopped = count(Inv::kStaleNotStopped);
  record.safety.peak_contact_force = safety.peak_contact_force;
  record.safety.max_velocity_ratio = safety.max_velocity_ratio;
  record.safety.min_position_margin = safety.min_position_margin;
  record.safety.stale_episodes = safety.stale_episodes;
  record.safety.longest_stop_s = safety.longest_stop_s;
  if (safety.has_violation) {
    const control::SafetyViolation& v = safety.first;
    record.safety.first_violation = fmt::format(
        "{} at {:.3f} s{}: {:.3f} against {:.3f}", control::to_string(v.invariant), v.t - t_exec0,
        v.joint >= 0 ? fmt::format(" (joint {})", v.joint + 1) : "", v.value, v.limit);
  }
  evidence.safety = record.safety;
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
  evidence.success = record.success;
  evidence.reason = record.reason;
  record.faults = std::move(faults.records);
  internal::evaluate_faults(record.faults, evidence);
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (journal) journal->finished(record);
  return record;
}

}  // namespace

TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options,
                      TrialJournal* journal, const TrialResume* resume) {
  if (!options.record_replay) return run_trial_into(prior, options, journal, resume, nullptr);
  auto replay = std::make_shared<TrialReplay>();
  TrialRecord record = run_trial_into(prior, options, journal, resume, replay.get());
  for (const FailureEvent& e : record.events) {
    replay->events.push_back({replay->t_execution_start + e.t, e.component, e.cause, e.signal,
                              e.detail, e.recovery});
  }
  record.replay = std::move(replay);
  return record;
}

}  // namespace maintbot::experiments
