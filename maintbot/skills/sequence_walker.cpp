// Session: the plan loop and the general sequences (4)–(6), decided by the rules (9)–(14).
#include <fmt/format.h>

#include <algorithm>
#include <utility>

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
      if (replanner && result_.replans < params_.max_replans) {
        ++result_.replans;
        if (!result_.failures.empty()) {
          result_.failures.back().recovery +=
              fmt::format("; replanned around '{}'", assembly_.component(c).name);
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
      names += fmt::format("{}'{}'", names.empty() ? "" : ", ", assembly_.component(c).name);
    }
    result_.reason = names.empty() ? "a manipulation primitive failed after its retries"
                                   : fmt::format("could not remove {}", names);
  }
  return std::move(result_);
}

// (4), slot by slot from the re-entry phase on. Each slot's rule is evaluated on the live state
// when the slot is reached, not when the plan was made.
bool Session::run_phases(const PlanStep& step, const PlanStep* next, Phase entry,
                         std::optional<StepFailure>& failure) {
  const std::optional<std::size_t> tool = tool_index(step.tool);
  if (!tool) {
    result_.reason = fmt::format("no {} in the tool rack for '{}'", model::to_string(step.tool),
                                 assembly_.component(step.component).name);
    return false;
  }
  bool put_away = false;  // (13), decided once for the carry to storage and the put
  for (const Slot& slot : kSequence4.slots) {
    if (entry > *slot.phase) continue;
    if (!run_slot(slot, step, next, *tool, put_away, failure)) return false;
  }
  return true;
}

bool Session::run_slot(const Slot& slot, const PlanStep& step, const PlanStep* next,
                       std::size_t tool, bool& put_away, std::optional<StepFailure>& failure) {
  const std::size_t c = step.component;
  // An explicit put MP is (6) itself: it has no approach and no process.
  const bool put_mp = step.mp == Mp::kPut;
  switch (slot.id) {
    case SlotId::kGetTool:
      return get_tool(tool, failure);
    case SlotId::kGetObj:
      return !kGetObjRule(sense_, holding(c)) || get_obj(c, tool, failure);
    case SlotId::kMoveToWork:
      return put_mp || approach(step, failure);
    case SlotId::kProcessObj:
      return put_mp || process(step, tool, failure);
    case SlotId::kMoveToStorage:
      // A put MP takes away what is held (in assembly its inverse is the fetch of getObj); after
      // a process, only when the next primitive is on another component.
      put_away =
          put_mp ? sense_ == PlanSense::kDisassembly && holding(c)
                 : kPutObjRule(next ? std::optional(next->component) : std::nullopt, c, holding(c));
      return !put_away || carry_to_storage(c, failure);
    case SlotId::kPut:
      return !put_away || put_down(c, tool, failure);
    case SlotId::kPutTool:
      return put_tool(next, failure);
    case SlotId::kRoughPos:
    case SlotId::kFinePos:
    case SlotId::kPutObj:
    case SlotId::kRelease:
      break;  // (5) and (6): walked by the slots that stand for them
  }
  return true;
}

// [getTool_i], rule (9). A different tool left on the flange (after a replan or a failure) goes
// back first, under (10): the step needs another tool than the one mounted.
bool Session::get_tool(std::size_t tool, std::optional<StepFailure>& failure) {
  const auto mounted = world_.robot.mounted_tool;
  if (mounted && mounted != tool && !world_.robot.held_object &&
      !exec(tool_change(false, *mounted, kPutToolRule.label), Phase::kTool, failure)) {
    return false;
  }
  return !kGetToolRule(tool, world_.robot.mounted_tool) ||
         exec(tool_change(true, tool, kGetToolRule.label), Phase::kTool, failure);
}

// [putTool_i], rule (10). After the last step, the tool the following work starts with counts as
// the next one.
bool Session::put_tool(const PlanStep* next, std::optional<StepFailure>& failure) {
  const std::optional<model::ToolKind> kind_next = next ? std::optional(next->tool) : then_tool_;
  const std::optional<std::size_t> tool_next =
      kind_next ? tool_index(*kind_next) : std::optional<std::size_t>();
  const bool is_last_step = !kind_next;
  if (!kPutToolRule(world_.robot.mounted_tool, tool_next, is_last_step) ||
      world_.robot.held_object) {
    return true;
  }
  return exec(tool_change(false, *world_.robot.mounted_tool, kPutToolRule.label_for(is_last_step)),
              Phase::kPutTool, failure);
}

// [getObj], rule (14): take the component from its storage place, after a move there that is
// (5) with a predefined goal, where (12) never holds: only (11) decides.
bool Session::get_obj(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
  const Pose X_WG = world_.objects[c].X_WC * interpreter_.grasp_frame(c);
  const Pose X_pre = translated(X_WG, Vector3(0, 0, params_.approach_distance));
  if (kRoughPosRule(X_pre, world_.robot.X_WT, params_.position_tolerance,
                    params_.angle_tolerance) &&
      !exec(rough_pos(X_pre, c), Phase::kGetObj, failure)) {
    return false;
  }
  // The screwdriver's bit finds the head by force; the gripper's open fingers straddle the
  // part, so it moves to the grasp pose and closes there.
  const bool screwdriver = assembly_.tools()[tool].kind == model::ToolKind::kScrewdriver;
  SkillPrimitive ap = screwdriver ? contact(ApKind::kGetObj, "getObj", X_WG, params_.engage_force,
                                            params_.approach_distance + 0.01, c, kGetObjRule.label)
                                  : stroke("getObj", X_WG, c, kGetObjRule.label);
  ap.kind = ApKind::kGetObj;
  ap.tau = {tool, ToolCmd::kClose, 0.0, true, 0.0};
  return exec(ap, Phase::kGetObj, failure);
}

// (4)'s first move, to the pre-pose of the work: (5) move → [roughPos] [finePos].
bool Session::approach(const PlanStep& step, std::optional<StepFailure>& failure) {
  const std::size_t c = step.component;
  const Pose X_pre = pre_pose(step);
  const std::optional<std::size_t> target = interpreter_.servo_target(c, sense_, world_);
  const bool fine =
      !position_fallback_ && target &&
      kFinePosRule(world_.objects[*target].source, !assembly_.component(*target).markers_C.empty());
  const Pose& X_goal = X_pre;  // finePos servoes at the pre-pose itself
  if (kRoughPosRule(X_goal, world_.robot.X_WT, params_.position_tolerance,
                    params_.angle_tolerance) &&
      !exec(rough_pos(X_goal, c), Phase::kMove, failure)) {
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
    if (pass > 0 && !exec(rough_pos(X_fine, c), Phase::kMove, failure)) return false;
    // eq. (8): TF = rgbd, all axes vsc, d = the desired image features, λ = f̂_g.
    SkillPrimitive ap = base(ApKind::kFinePos, "finePos", kFinePosRule.label, c);
    ap.hm.frame = TaskFrame::kRgbd;
    ap.hm.control = all_axes(ControlMode::kVsc);
    ap.hm.X_WG = X_fine;
    ap.hm.vsc_component = target;
    ap.hm.features_des = interpreter_.project_markers(
        *target, t.X_WC, X_fine * interpreter_.camera_in_tcp(world_.robot.mounted_tool));
    ap.lambda.success = {{PredicateKind::kFeatureError, kZ, 0.0, params_.feature_tolerance, 0.0}};
    ap.lambda.timeout = params_.timeout_fine;
    if (!exec(ap, Phase::kMove, failure)) return false;
    if (!servo_again_) return true;
  }
  return true;
}

// (4)'s second move, with the component to above its storage place: (5) with a predefined goal,
// where (12) never holds, so only (11) decides.
bool Session::carry_to_storage(std::size_t c, std::optional<StepFailure>& failure) {
  const Pose X_pre = storage_pre_pose(c);
  return !kRoughPosRule(X_pre, world_.robot.X_WT, params_.position_tolerance,
                        params_.angle_tolerance) ||
         exec(rough_pos(X_pre, c), Phase::kPut, failure);
}

// (6) put → [putObj_j] [move]: place with contact detection and release, then the release move,
// which follows every putObj.
bool Session::put_down(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
  SkillPrimitive ap = contact(ApKind::kPutObj, "putObj", storage_grasp(c), params_.place_force,
                              params_.approach_distance + 0.01, c, kPutObjRule.label);
  ap.tau = {tool, ToolCmd::kOpen, 0.0, true, 0.0};
  if (!exec(ap, Phase::kPut, failure)) return false;
  SkillPrimitive release = rough_pos(storage_pre_pose(c), c);
  release.kind = ApKind::kRelease;
  release.name = "release";
  return exec(release, Phase::kPut, failure);
}

bool Session::put(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
  return carry_to_storage(c, failure) && put_down(c, tool, failure);
}

}  // namespace maintbot::skills::internal
