#include "maintbot/execution/task.hpp"

#include <algorithm>

#include "maintbot/core/error.hpp"
#include "maintbot/perception/fusion.hpp"

namespace maintbot::execution {

std::string_view to_string(TaskStage stage) {
  return stage == TaskStage::kDisassembly ? "disassembly" : "assembly";
}

planning::TaskPlan plan_task(const model::Assembly& assembly,
                             const planning::Observations& observed,
                             const planning::PlannerOptions& options) {
  return planning::TaskPlanner(options).plan(assembly, observed);
}

model::Assembly model_as_found(const model::Assembly& prior,
                               const planning::Observations& observed) {
  // Fused without dropping anything, the indices stay the prior's; contacts the displacement
  // breaks, as with a missing screw's bore, leave the model.
  std::vector<perception::Observation> as_found;
  const auto move_in_model = [&](std::size_t c, const Pose& X_WC) {
    perception::Observation o;
    o.component = c;
    o.status = perception::ComponentStatus::kDisplaced;
    o.X_WC = X_WC;
    as_found.push_back(o);
  };
  const auto observed_apart = [&](std::size_t c) {
    return std::count(observed.absent.begin(), observed.absent.end(), c) > 0 ||
           std::any_of(observed.displaced.begin(), observed.displaced.end(),
                       [&](const auto& d) { return d.component == c; });
  };
  for (const auto& [c, X_WC] : observed.displaced) {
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
  return model::Assembly(perception::fuse(prior, as_found).data);
}

namespace {

// The profile with what only the robot can tell: the home pose, the camera in each tool's
// TCP frame and how far and how fast its wrist turns a gripped part per stroke.
ExecutionProfile with_robot(ExecutionProfile profile, const robot::RobotInterface& robot,
                            const std::vector<Pose>& X_KT) {
  profile.skills.X_WT_home = robot.tcp_pose();
  profile.skills.X_TCam_per_tool = camera_in_tool_frames(robot, X_KT);
  const robot::JointLimits& limits = robot.kinematics().limits();
  profile.skills.turn_stroke = wrist_stroke(robot.kinematics());
  profile.skills.wrist_rate = std::min(profile.controller.position.max_angular_velocity,
                                       limits.velocity(limits.velocity.size() - 1));
  return profile;
}

}  // namespace

TaskRun::TaskRun(const model::Assembly& assembly, const planning::TaskPlan& plan,
                 robot::RobotInterface& robot, RunOptions options)
    : assembly_(assembly),
      plan_(plan),
      options_(std::move(options)),
      executor_(assembly, robot,
                with_robot(options_.profile, robot, options_.tool_coupling_offsets),
                options_.tool_coupling_offsets),
      world_(options_.world ? *options_.world
                            : skills::WorldState::nominal(assembly, robot.tcp_pose())) {}

void TaskRun::set_observers(skills::ApObserver disassembly, skills::ApObserver assembly,
                            std::function<void(TaskStage)> stage_started) {
  options_.disassembly_observer = std::move(disassembly);
  options_.assembly_observer = std::move(assembly);
  options_.stage_started = std::move(stage_started);
}

TaskResult TaskRun::run(skills::Executor* through) {
  if (ran_) throw ScenarioError("a TaskRun runs once");
  ran_ = true;
  TaskResult result;
  skills::Executor& executor = through != nullptr ? *through : executor_;
  const model::Assembly found = model_as_found(assembly_, options_.observed);
  const skills::Interpreter interpreter(found, executor_.profile().skills);
  const planning::TaskPlanner planner(options_.planner);
  const skills::Replanner replanner =
      [&](const skills::WorldState& w,
          const std::vector<std::size_t>& unremovable) -> std::optional<planning::Plan> {
    planning::PlanRequest request;
    request.unremovable = unremovable;
    for (std::size_t i = 0; i < w.objects.size(); ++i) {
      if (w.objects[i].status == skills::ObjectStatus::kStored)
        request.already_removed.push_back(i);
    }
    if (w.robot.mounted_tool) request.current_tool = assembly_.tools()[*w.robot.mounted_tool].kind;
    const planning::TaskPlan again = planner.plan(assembly_, options_.observed, request);
    result.replanning_ms += again.planning_time_ms;
    if (again.disassembly.steps.empty()) return std::nullopt;
    return again.disassembly;
  };
  // The tool the assembly starts with stays on the flange between the two (the planner
  // sequenced both so that it is the one the disassembly ends with where it can).
  const planning::Plan& disassembly = plan_.disassembly;
  const std::optional<model::ToolKind> last_tool =
      plan_.assembly.steps.empty() || !options_.put_back
          ? std::nullopt
          : std::optional(plan_.assembly.steps.front().tool);
  if (options_.stage_started) options_.stage_started(TaskStage::kDisassembly);
  result.disassembly = interpreter.run(disassembly, executor, world_, replanner, 0.0,
                                       options_.disassembly_observer, last_tool);
  result.removed = planning::Plan{planning::PlanSense::kDisassembly, {}};
  for (const planning::PlanStep& s : disassembly.steps) {
    if (world_.objects[s.component].status == skills::ObjectStatus::kStored) {
      result.removed.steps.push_back(s);
    }
  }
  result.times = result.disassembly.times;
  result.success = result.disassembly.success;
  if (options_.put_back) {
    // Assembly: the planned one when everything planned came off, else the inverse of what was
    // taken apart.
    const bool all_removed = result.removed.steps.size() == disassembly.steps.size();
    if (options_.stage_started) options_.stage_started(TaskStage::kAssembly);
    result.assembly =
        interpreter.run(all_removed ? plan_.assembly : planning::inverse(result.removed), executor,
                        world_, {}, result.disassembly.times.total(), options_.assembly_observer);
    result.times += result.assembly.times;
    result.success = result.success && result.assembly.success;
  }
  result.mp_count = static_cast<int>(disassembly.steps.size() +
                                     (options_.put_back ? result.removed.steps.size() : 0));
  result.ap_count = static_cast<int>(result.disassembly.log.size() + result.assembly.log.size());
  if (!result.disassembly.success) {
    result.reason = "disassembly: " + result.disassembly.reason;
  } else if (options_.put_back && !result.assembly.success) {
    result.reason = "assembly: " + result.assembly.reason;
  }
  return result;
}

TaskResult run_task(const model::Assembly& assembly, robot::RobotInterface& robot,
                    RunOptions options) {
  const planning::TaskPlan plan = plan_task(assembly, options.observed, options.planner);
  if (!plan.complete()) {
    TaskResult result;
    result.reason = "planning: " + planning::describe_blockage(assembly, plan);
    return result;
  }
  TaskRun run(assembly, plan, robot, std::move(options));
  return run.run();
}

}  // namespace maintbot::execution
