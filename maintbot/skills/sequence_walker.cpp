// Session: the plan loop and the general sequences (4)–(6), decided by the rules (9)–(14).
#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "maintbot/skills/rules.hpp"
#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills::internal {

RunResult Session::run(const planning::Plan& initial, const Replanner& replanner) {
  planning::Plan plan = initial;
  std::size_t i = 0;
  bool all_done = true;
  std::vector<std::size_t> left_out;  // assembly: components that stay out
  while (i < plan.steps.size()) {
    const PlanStep& step = plan.steps[i];
    const PlanStep* next = i + 1 < plan.steps.size() ? &plan.steps[i + 1] : nullptr;
    if (execute_step(plan.sense, step, next, i)) {
      ++i;
      continue;
    }
    all_done = false;
    const std::size_t c = step.component;
    if (plan.sense == PlanSense::kDisassembly) {
      if (std::find(result_.unremovable.begin(), result_.unremovable.end(), c) ==
          result_.unremovable.end()) {
        result_.unremovable.push_back(c);
      }
      if (replanner && result_.replans < p_.max_replans) {
        ++result_.replans;
        if (!result_.failures.empty()) {
          result_.failures.back().recovery +=
              fmt::format("; replanned around '{}'", a_.component(c).name);
        }
        std::optional<planning::Plan> again = replanner(world_, result_.unremovable);
        if (!again || again->steps.empty()) break;
        plan = std::move(*again);
        i = 0;
        continue;
      }
    }
    // Assembly: the component stays out. Still in the gripper, it goes back to its storage
    // place first (a robot that carried it on would fetch the next tool with it in hand); if
    // that fails too, the run stops. What goes onto it stays out with it.
    if (!leave_out(c)) break;
    left_out.push_back(c);
    ++i;
    while (i < plan.steps.size() && rests_on(plan.steps[i].component, left_out)) {
      result_.failures.push_back(left_out_record(plan.steps[i].component, c));
      left_out.push_back(plan.steps[i].component);
      ++i;
    }
  }
  result_.success = all_done && result_.unremovable.empty();
  if (!result_.success && result_.reason.empty()) {
    std::string names;
    for (std::size_t c : result_.unremovable) {
      names += fmt::format("{}'{}'", names.empty() ? "" : ", ", a_.component(c).name);
    }
    result_.reason = names.empty() ? "a manipulation primitive failed after its retries"
                                   : fmt::format("could not remove {}", names);
  }
  return std::move(result_);
}

bool Session::run_phases(const PlanStep& step, const PlanStep* next, Phase entry,
                         std::optional<StepFailure>& failure) {
  const std::size_t c = step.component;
  const std::optional<std::size_t> tool = tool_index(step.tool);
  if (!tool) {
    result_.reason = fmt::format("no {} in the tool rack for '{}'", model::to_string(step.tool),
                                 a_.component(c).name);
    return false;
  }
  if (entry <= Phase::kTool) {
    // A different tool left on the flange (after a replan or a failure) goes back first.
    const auto mounted = world_.robot.mounted_tool;
    if (mounted && mounted != tool && !world_.robot.held_object &&
        !exec(tool_change(false, *mounted, "(10) tool_{i+1} != tool_i"), Phase::kTool, failure)) {
      return false;
    }
    if (rule_get_tool(tool, world_.robot.mounted_tool) &&
        !exec(tool_change(true, *tool, "(9) tool_i != tool_{i-1}"), Phase::kTool, failure)) {
      return false;
    }
  }
  if (entry <= Phase::kGetObj && rule_get_obj(sense_, holding(c)) &&
      (step.mp != Mp::kPut || sense_ == PlanSense::kAssembly)) {
    if (!get_obj(c, *tool, failure)) return false;
  }
  if (step.mp == Mp::kPut) {
    // An explicit put: (6) [putObj] [move]. In assembly its inverse is the fetch above.
    if (sense_ == PlanSense::kDisassembly && entry <= Phase::kPut && holding(c) &&
        !put(c, *tool, failure)) {
      return false;
    }
  } else {
    if (entry <= Phase::kMove && !approach(step, failure)) return false;
    if (entry <= Phase::kProcess && !process(step, *tool, failure)) return false;
    // (4) ... move put: only when the next primitive is on another component, rule (13).
    if (entry <= Phase::kPut &&
        rule_put_obj(next ? std::optional(next->component) : std::nullopt, c, holding(c)) &&
        !put(c, *tool, failure)) {
      return false;
    }
  }
  // After the last step, the tool the following work starts with counts as the next one.
  const std::optional<model::ToolKind> kind_next = next ? std::optional(next->tool) : then_tool_;
  const std::optional<std::size_t> tool_next =
      kind_next ? tool_index(*kind_next) : std::optional<std::size_t>();
  if (rule_put_tool(world_.robot.mounted_tool, tool_next, !kind_next) &&
      !world_.robot.held_object &&
      !exec(tool_change(false, *world_.robot.mounted_tool,
                        kind_next ? "(10) tool_{i+1} != tool_i" : "(10) MP_{i+1} = {}"),
            Phase::kPutTool, failure)) {
    return false;
  }
  return true;
}

// (14) getObj: take the component from its storage place.
bool Session::get_obj(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
  const Pose X_WG = world_.objects[c].X_WC * in_.grasp_frame(c);
  const Pose X_pre = translated(X_WG, Vector3(0, 0, p_.approach_distance));
  if (rule_rough_pos(X_pre, world_.robot.X_WT, p_.position_tolerance, p_.angle_tolerance) &&
      !exec(rough_pos(X_pre, c, "(11) p_g != p_robot"), Phase::kGetObj, failure)) {
    return false;
  }
  // The screwdriver's bit finds the head by force; the gripper's open fingers straddle the
  // part, so it moves to the grasp pose and closes there.
  const bool screwdriver = a_.tools()[tool].kind == model::ToolKind::kScrewdriver;
  SkillPrimitive ap = screwdriver
                          ? contact(ApKind::kGetObj, "getObj", X_WG, p_.engage_force,
                                    p_.approach_distance + 0.01, c, "(14) MP in assemblySequence")
                          : stroke("getObj", X_WG, c, "(14) MP in assemblySequence");
  ap.kind = ApKind::kGetObj;
  ap.tau = {tool, ToolCmd::kClose, 0.0, true, 0.0};
  return exec(ap, Phase::kGetObj, failure);
}

// (5) move → [roughPos] [finePos] to the pre-pose of the work.
bool Session::approach(const PlanStep& step, std::optional<StepFailure>& failure) {
  const std::size_t c = step.component;
  const Pose X_pre = pre_pose(step);
  const std::optional<std::size_t> target = in_.servo_target(c, sense_, world_);
  const bool fine =
      !position_fallback_ && target &&
      rule_fine_pos(world_.objects[*target].source, !a_.component(*target).markers_C.empty());
  const Pose& X_goal = X_pre;  // finePos servoes at the pre-pose itself
  if (rule_rough_pos(X_goal, world_.robot.X_WT, p_.position_tolerance, p_.angle_tolerance) &&
      !exec(rough_pos(X_goal, c, "(11) p_g != p_robot"), Phase::kMove, failure)) {
    return false;
  }
  if (!fine) return true;
  // A servo that closed from outside its basin corrected the survey (see relocalized()) and
  // may have left the camera tilted where its markers look alike: once more from the
  // corrected pre-pose, reached under position control, inside the basin.
  for (int pass = 0; pass < 2; ++pass) {
    servo_again_ = false;
    const ObjectState& t = world_.objects[*target];
    const Pose X_fine = pass == 0 ? X_goal : pre_pose(step);
    if (pass > 0 && !exec(rough_pos(X_fine, c, "(11) p_g != p_robot"), Phase::kMove, failure)) {
      return false;
    }
    // eq. (8): TF = rgbd, all axes vsc, d = the desired image features, λ = f̂_g.
    SkillPrimitive ap = base(ApKind::kFinePos, "finePos", "(12) p_g != p_vp", c);
    ap.hm.frame = TaskFrame::kRgbd;
    ap.hm.control = all_axes(ControlMode::kVsc);
    ap.hm.X_WG = X_fine;
    ap.hm.vsc_component = target;
    ap.hm.features_des =
        in_.project_markers(*target, t.X_WC, X_fine * in_.camera_in_tcp(world_.robot.mounted_tool));
    ap.lambda.success = {{PredicateKind::kFeatureError, kZ, 0.0, p_.feature_tolerance, 0.0}};
    ap.lambda.timeout = p_.timeout_fine;
    if (!exec(ap, Phase::kMove, failure)) return false;
    if (!servo_again_) return true;
  }
  return true;
}

// (6) put → [putObj] [move]: carry to the storage, place with contact detection, release,
// and the release move.
bool Session::put(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
  const Component& comp = a_.component(c);
  const Pose X_WG = *comp.X_WS * in_.grasp_frame(c);
  const Pose X_pre = translated(X_WG, Vector3(0, 0, p_.approach_distance));
  if (rule_rough_pos(X_pre, world_.robot.X_WT, p_.position_tolerance, p_.angle_tolerance) &&
      !exec(rough_pos(X_pre, c, "(11) p_g != p_robot"), Phase::kPut, failure)) {
    return false;
  }
  SkillPrimitive ap = contact(ApKind::kPutObj, "putObj", X_WG, p_.place_force,
                              p_.approach_distance + 0.01, c, "(13) C_{i+1} != C_i");
  ap.tau = {tool, ToolCmd::kOpen, 0.0, true, 0.0};
  if (!exec(ap, Phase::kPut, failure)) return false;
  SkillPrimitive release = rough_pos(X_pre, c, "(11) p_g != p_robot");
  release.kind = ApKind::kRelease;
  release.name = "release";
  return exec(release, Phase::kPut, failure);
}

}  // namespace maintbot::skills::internal
