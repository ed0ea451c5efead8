// The stages of a trial up to its plan (cell, survey, belief) and the run's helpers;
// trial_stages.hpp.
#include "maintbot/experiments/trial_stages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "maintbot/experiments/survey.hpp"
#include "maintbot/experiments/variant.hpp"
#include "maintbot/sim/arm_drives.hpp"
#include "maintbot/sim/arm_kinematics.hpp"

namespace maintbot::experiments::internal {
namespace {

// The world with boxes no model knows standing in it (static, like the machine's base).
model::Assembly with_obstacles(const model::Assembly& world,
                               const std::vector<execution::KnownBox>& boxes) {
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

bool found(const perception::Observation& o) {
  return o.status == perception::ComponentStatus::kPresent ||
         o.status == perception::ComponentStatus::kDisplaced;
}

}  // namespace

std::pair<double, double> component_error(const model::Shape& shape, const Pose& X_a,
                                          const Pose& X_b) {
  const double angle =
      shape.type == model::ShapeType::kCylinder
          ? std::acos(std::clamp(X_a.linear().col(2).dot(X_b.linear().col(2)), -1.0, 1.0))
          : rotation_angle(X_a, X_b);
  return {translation_distance(X_a, X_b), angle};
}

void load_arm(TrialContext& t) {
  t.chain.emplace(sim::load_arm_kinematics(t.options.arm_mjcf));
  t.link_shapes = sim::arm_link_shapes(t.options.arm_mjcf);
}

void build_cell(TrialContext& t) {
  const TrialOptions& options = t.options;
  // The real world: the drawn pose and the variant's deviations beyond the prior's uncertainty.
  model::AssemblyData truth_data = t.prior.data();
  truth_data.X_WA = t.world.X_WA_true;
  const ScenarioVariant variant = make_variant(t.prior, trial_variant(options));
  t.record.variant = variant.description;
  t.truth.emplace(apply_variant(model::Assembly(truth_data), variant));
  t.cell = sim::build_cell(with_obstacles(*t.truth, options.obstacles), options.arm_mjcf);
  t.config.seed = options.seed;
  t.config.faults.force_torque.force_noise_n = options.ft_noise;
  t.config.faults.force_torque.torque_noise_nm = 0.1 * options.ft_noise;
  t.config.faults.camera.pixel_noise_px = options.pixel_noise;
  load_arm(t);
  // The arm's own drives (its drives file beside the arm file, if it has one).
  sim::apply_arm_drives(sim::read_arm_drives(options.arm_mjcf, t.chain->dof()), t.config);
  t.robot = std::make_unique<sim::SimulatedRobot>(t.cell, t.config);
  t.arm = t.robot.get();
  t.profile = execution::make_profile(options.profile);
  for (const model::Tool& tool : t.prior.tools()) {
    for (const sim::ToolLayout& l : t.cell.layout.tools) {
      if (l.name == tool.name) t.X_KT.push_back(l.X_KT);
    }
  }
}

bool survey_and_score(TrialContext& t, bool resumed) {
  const TrialOptions& options = t.options;
  if (options.perception == PerceptionMode::kRendered) {
    SurveyOptions survey_options;
    survey_options.depth_noise_m = options.depth_noise;
    survey_options.seed = options.seed;
    survey_options.joint_speed = std::min(1.0, t.profile.controller.position.max_angular_velocity);
    survey_options.localize = !resumed;
    survey_options.link_shapes = t.link_shapes;
    const SurveyResult surveyed =
        survey(*t.robot, *t.chain, t.prior, plan_survey(t.prior), survey_options);
    if (!surveyed.failure.empty()) {
      t.record.perception = t.world.perception;
      t.record.failure_cause = "sense_and_control";
      t.record.reason = "perception: " + surveyed.failure;
      return false;
    }
    t.map = surveyed.map;
    if (!resumed) {
      t.world.observations = surveyed.observations;
      t.world.perception.frames = static_cast<int>(surveyed.frames);
      t.world.perception.coverage = surveyed.coverage;
      t.world.perception.motion_time_s = surveyed.motion_time_s;
      t.world.perception.compute_ms = surveyed.compute_ms;
      t.world.perception.localization_ms = surveyed.localization_ms;
    }
  }
  t.record.perception = t.world.perception;
  t.record.perception.components.clear();
  t.perception_error.assign(t.prior.components().size(), std::nullopt);
  // Against the simulator's ground truth.
  const sim::GroundTruth& truth = t.robot->truth();
  for (const perception::Observation& o : t.world.observations) {
    ComponentPerception c;
    c.component = o.name;
    c.status = std::string(perception::to_string(o.status));
    c.in_world = t.truth->find_component(o.name).has_value();
    if (c.in_world) {
      const Pose X_true = truth.component_pose(truth.component_index(o.name));
      if (found(o)) {
        // A cylinder's turn about its axis is not observed: only its position error counts.
        const bool cylinder =
            t.prior.component(o.component).shape.type == model::ShapeType::kCylinder;
        t.perception_error[o.component] =
            std::make_pair(Vector3(o.X_WC.translation() - X_true.translation()),
                           cylinder ? Rotation(Rotation::Identity())
                                    : Rotation(X_true.linear().transpose() * o.X_WC.linear()));
      }
      std::tie(c.position_error, c.angle_error) =
          component_error(t.prior.component(o.component).shape, o.X_WC, X_true);
      if (found(o) && !t.prior.component(o.component).is_base()) {
        t.record.perception.max_position_error =
            std::max(t.record.perception.max_position_error, c.position_error);
        t.record.perception.max_angle_error =
            std::max(t.record.perception.max_angle_error, c.angle_error);
      }
    }
    t.record.perception.components.push_back(c);
  }
  return true;
}

bool form_belief(TrialContext& t, bool resumed) {
  const std::vector<perception::Observation>& observations = t.world.observations;
  // The interpreter works on the perceived poses, the planner on the deviations. The planner
  // keeps the present components at their prior poses, so a displaced one is handed over
  // relative to the perceived base (the work piece's own offset within its uncertainty would
  // otherwise break its contacts with neighbours at their prior poses).
  Pose X_correction = Pose::Identity();
  for (const perception::Observation& o : observations) {
    if (found(o) && t.prior.component(o.component).is_base()) {
      X_correction = o.X_WC * o.X_WC_prior.inverse();
      break;
    }
  }
  if (t.options.perception == PerceptionMode::kRendered && !resumed) {
    t.world.X_WA_perceived = X_correction * t.prior.X_WA();
  }
  skills::WorldState world = skills::WorldState::nominal(t.prior, t.arm->tcp_pose());
  for (const perception::Observation& o : observations) {
    skills::ObjectState& object = world.objects[o.component];
    switch (o.status) {
      case perception::ComponentStatus::kAbsent:
        if (t.prior.component(o.component).is_base()) break;  // a failed view, not a gone machine
        object.status = skills::ObjectStatus::kAbsent;
        t.seen.absent.push_back(o.component);
        break;
      case perception::ComponentStatus::kDisplaced:
        t.seen.displaced.push_back({o.component, X_correction.inverse() * o.X_WC});
        [[fallthrough]];
      case perception::ComponentStatus::kPresent:
        object.X_WC = o.X_WC;
        object.source = skills::PoseSource::kPerceived;
        break;
      case perception::ComponentStatus::kUnobserved:
        break;  // the prior stands
    }
  }
  t.belief = std::move(world);

  // A component seen where its contacts cannot hold (a screw tilted in its thread) is a world
  // the relational model cannot describe: the trial ends there as a planning outcome that names
  // it, rather than planning on contacts the observation contradicts.
  if (std::string contradiction = contradicted_contacts(t.prior, observations);
      !contradiction.empty()) {
    t.record.failure_cause = "planning";
    t.record.reason = "perception: " + std::move(contradiction);
    return false;
  }
  // Perceived poses carry millimetres of error: axes that close are one line (the model's own
  // 0.1 mm tolerance would turn a perceived bore and its screw's thread into two).
  t.planner.tolerances.coaxial_m = 0.003;
  return true;
}

bool record_plan(const model::Assembly& prior, const planning::TaskPlan& plan,
                 TrialRecord& record) {
  for (const planning::PlanStep& s : plan.disassembly.steps) {
    if (record.plan.empty() || record.plan.back() != prior.component(s.component).name) {
      record.plan.push_back(prior.component(s.component).name);
    }
  }
  if (plan.complete()) return true;
  record.failure_cause = "planning";
  record.reason = planning::describe_blockage(prior, plan);
  return false;
}

execution::RunOptions task_options(const TrialContext& t) {
  execution::RunOptions options;
  options.profile = t.profile;
  options.tool_coupling_offsets = t.X_KT;
  options.planner = t.planner;
  options.observed = t.seen;
  options.world = t.belief;
  return options;
}

void add_events(const model::Assembly& a, const skills::RunResult& run, TrialRecord& record) {
  for (const skills::FailureRecord& f : run.failures) {
    FailureEvent e;
    e.component = f.component ? a.component(*f.component).name : "";
    e.cause = std::string(skills::to_string(f.cause));
    e.signal = std::string(skills::to_string(f.signal));
    e.detail = f.detail;
    e.recovery = f.recovery;
    e.t = f.t;
    record.events.push_back(e);
  }
}

control::SafetyMonitorLimits monitor_limits(const TrialContext& t) {
  control::SafetyMonitorLimits limits;
  limits.max_contact_force = t.profile.controller.safety.max_contact_force;
  limits.max_data_age = t.profile.controller.safety.max_wrench_age;
  limits.joints = execution::arm_joint_limits(*t.chain, t.profile);
  return limits;
}

execution::RobotExecutor::RelocalizationOptions relocalization_options(const TrialContext& t) {
  execution::RobotExecutor::RelocalizationOptions options;
  options.enabled = true;
  options.depth_noise_m = t.options.depth_noise;
  options.seed = t.options.seed;
  return options;
}

std::shared_ptr<execution::TransferPlanner> transfer_planner(TrialContext& t) {
  if (t.options.transfers == execution::TransferMethod::kStraight) return nullptr;
  // The rack slots are modelled exactly (their tools come and go), not by the map's stale view.
  if (t.map) {
    for (std::size_t k = 0; k < t.prior.tools().size(); ++k) {
      t.map->clear(
          execution::bounds_of(execution::parked_tool_box(t.prior.tools()[k], t.X_KT[k]), 0.015));
    }
  }
  execution::TransferPlannerOptions options;
  options.method = t.options.transfers;
  options.path.velocity_scale = std::min(1.0, t.profile.controller.position.max_angular_velocity) /
                                t.chain->limits().velocity.maxCoeff();
  options.path.seed = t.options.seed;
  options.link_shapes = t.link_shapes;
  return std::make_shared<execution::TransferPlanner>(*t.chain, t.map, options);
}

}  // namespace maintbot::experiments::internal
