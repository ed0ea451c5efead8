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

}  // namespace

TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  TrialRecord record;
  record.index = options.index;
  record.seed = options.seed;
  std::mt19937_64 rng(options.seed);
  const auto uniform = [&](double half) {
    return std::uniform_real_distribution<double>(-half, half)(rng);
  };
  std::normal_distribution<double> normal(0.0, 1.0);

  // The real world: the work piece off its CAD prior within the scenario's uncertainty.
  model::AssemblyData truth_data = prior.data();
  if (options.randomize) {
    const model::Uncertainty& u = prior.uncertainty();
    truth_data.X_WA =
        prior.X_WA() * yaw_and_shift(uniform(u.position), uniform(u.position), uniform(u.rotation));
  }
  const model::Assembly truth(truth_data);
  const sim::CellDescription cell = sim::build_cell(truth, options.arm_mjcf);
  sim::SimConfig config;
  config.seed = options.seed;
  config.faults.force_torque.force_noise_n = options.ft_noise;
  config.faults.force_torque.torque_noise_nm = 0.1 * options.ft_noise;
  config.faults.camera.pixel_noise_px = options.pixel_noise;
  sim::SimulatedRobot robot(cell, config);

  // Perception: the work piece localized with noise (stands in for the RGB-D localization).
  const Pose X_WA_perceived =
      truth.X_WA() * yaw_and_shift(options.localization_noise * normal(rng),
                                   options.localization_noise * normal(rng),
                                   options.localization_angle_noise * normal(rng));
  skills::WorldState world = skills::WorldState::nominal(prior, robot.tcp_pose());
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    world.objects[i].X_WC = X_WA_perceived * prior.component(i).X_AC;
    world.objects[i].source = skills::PoseSource::kPerceived;
  }

  // Plan.
  const planning::TaskPlanner planner;
  const planning::TaskPlan plan = planner.plan(prior);
  record.planning_time_ms = plan.planning_time_ms;
  if (!plan.complete()) {
    record.failure_cause = "planning";
    record.reason = planning::describe_blockage(prior, plan);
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
  SimExecutor executor(prior, robot, profile, X_KT);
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
  const skills::RunResult dis = interpreter.run(plan.disassembly, executor, world, replanner);
  add_events(prior, dis, 0.0, record);
  // Assembly: the inverse of what was taken apart.
  planning::Plan removed{planning::PlanSense::kDisassembly, {}};
  for (const planning::PlanStep& s : plan.disassembly.steps) {
    if (world.objects[s.component].status == skills::ObjectStatus::kStored) removed.steps.push_back(s);
  }
  const double t_dis = dis.times.total();
  const skills::RunResult as =
      interpreter.run(planning::inverse(removed), executor, world, {}, t_dis);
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
  return record;
}

}  // namespace maintbot::experiments
