// Session: processObj of the general sequence (4), the process-defined steps of an MP.
#include <fmt/format.h>

#include <algorithm>
#include <numbers>
#include <utility>

#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills::internal {
namespace {

// m a part turned out moves beyond its thread's rise once it is free of the thread.
constexpr double kFreeTravel = 0.004;

}  // namespace

bool Session::process(const PlanStep& step, std::size_t tool, std::optional<StepFailure>& failure) {
  const std::size_t c = step.component;
  const bool screwdriver = assembly_.tools()[tool].kind == model::ToolKind::kScrewdriver;
  const Vector3 into = step_direction_into(step);
  const Pose X_start = work_start(step);
  const std::string rule = process_label(step.mp);
  const auto run = [&](SkillPrimitive ap) { return exec(std::move(ap), Phase::kProcess, failure); };
  const double torque = torque_this_try(assembly_.tools()[tool].max_torque);
  const double turns = step.pitch > 0.0 ? step.travel / step.pitch : 0.0;
  // How far the component must move along its axis to be clear of every bore.
  const double clear = std::max(step.travel, step.clear_travel);

  if (sense_ == PlanSense::kDisassembly) {
    const Vector3 out = step.direction_W;
    if (screwdriver) {
      // Approach along the screw axis, engage the bit under force control, turn out while
      // following the thread, retract holding the screw.
      if (!run(stroke("approach", translated(X_start, -into * params_.standoff), c, rule)))
        return false;
      if (!run(contact(ApKind::kProcess, "engage", X_start, params_.engage_force,
                       params_.standoff + params_.engage_travel, c, rule))) {
        return false;
      }
      SkillPrimitive turn =
          contact(ApKind::kProcess, "turn", translated(X_start, out * step.travel),
                  params_.follow_force, 0.0, c, rule);
      // Half a turn beyond the thread's length makes sure it has run out.
      comply_across_axis(turn);  // the bit follows the screw's axis, as in a floating holder
      turn.tau = {tool, ToolCmd::kUnscrew, torque, false, 2.0 * std::numbers::pi * (turns + 0.5)};
      turn.lambda.success = {tool_done()};
      turn.lambda.failure = {tool_fault()};
      turn.lambda.timeout = 2.0 * turns * 2.0 * std::numbers::pi / params_.turn_rate + 5.0;
      if (!run(turn)) return false;
      return run(
          stroke("retract", translated(X_start, out * (clear + params_.lift_clearance)), c, rule));
    }
    if (!run(stroke("approach", X_start, c, rule))) return false;
    // Close compliant across the tool axis: the fingers centre on the part the assembly holds
    // instead of pressing it against its bore.
    SkillPrimitive grasp = tool_only("grasp", tool, ToolCmd::kClose, c, rule);
    grasp.hm.frame = TaskFrame::kTool;
    grasp.hm.control = all_axes(ControlMode::kPos);
    comply_across_axis(grasp);
    along_work(grasp, nominal_grasp(c), into);
    if (!run(grasp)) return false;
    if (step.mp == Mp::kTwist && !turn_strokes(step, tool, ToolCmd::kTurnOut, c, rule, failure)) {
      return false;
    }
    SkillPrimitive lift = stroke(step.mp == Mp::kPull ? "pull" : "lift",
                                 translated(X_start, out * (clear + params_.lift_clearance)), c,
                                 rule, {force_above(kZ, params_.pull_guard_force)});
    if (step.mp == Mp::kPull) {
      // Out of a bore: compliant across the axis (zero force) so the part centres itself
      // instead of binding, position-controlled along it under the force guard.
      lift.hm.frame = TaskFrame::kTool;
      lift.hm.speed = params_.contact_speed;
      comply_across_axis(lift);
    }
    along_work(lift, nominal_grasp(c), into);
    return run(lift);
  }

  // Assembly: the component is held at the pre-pose above its joint.
  const Pose X_target = translated(X_start, into * step.travel);
  if (!run(stroke("approach", translated(X_start, -into * params_.standoff), c, rule)))
    return false;
  if (screwdriver) {
    if (!run(contact(ApKind::kProcess, "engage", X_start, params_.engage_force,
                     params_.standoff + params_.engage_travel, c, rule))) {
      return false;
    }
    SkillPrimitive turn =
        contact(ApKind::kProcess, "turn", X_target, params_.follow_force, 0.0, c, rule);
    comply_across_axis(turn);
    turn.tau = {tool, ToolCmd::kScrew, torque, false, 0.0};
    turn.lambda.success = {tool_done()};
    turn.lambda.failure = {tool_fault()};
    turn.lambda.timeout = 2.0 * turns * 2.0 * std::numbers::pi / params_.turn_rate + 5.0;
    if (!run(turn)) return false;
  } else if (step.mp == Mp::kPull) {
    // Insertion: force along the axis, compliant across it (zero force) so the bore's lead-in
    // centres the part, as in the pull.
    SkillPrimitive insert =
        contact(ApKind::kProcess, "insert", X_target, params_.insert_force, 0.0, c, rule);
    comply_across_axis(insert);
    along_work(insert, nominal_grasp(c), into);
    insert.lambda.success = {force_above(kZ, 0.8 * params_.insert_force),
                             travelled(params_.standoff + step.travel - 0.001)};
    insert.lambda.all_of = true;
    insert.lambda.failure = {};
    insert.lambda.timeout = params_.timeout_contact + 10.0 * step.travel / 0.01;
    if (!run(insert)) return false;
  } else {
    SkillPrimitive place = contact(ApKind::kProcess, "place", X_start, params_.place_force,
                                   params_.standoff + 0.01, c, rule);
    along_work(place, nominal_grasp(c), into);
    if (!run(std::move(place))) return false;
    if (step.mp == Mp::kTwist && !turn_strokes(step, tool, ToolCmd::kTurnIn, c, rule, failure)) {
      return false;
    }
  }
  if (!run(tool_only("release", tool, ToolCmd::kOpen, c, rule))) return false;
  return run(stroke("retract", translated(X_target, -into * params_.approach_distance), c, rule));
}

// {processObj}: gripper turning strokes, repeated until the thread lets go (or is seated).
bool Session::turn_strokes(const PlanStep& step, std::size_t tool, ToolCmd cmd, std::size_t c,
                           std::string_view rule, std::optional<StepFailure>& failure) {
  const double sign = cmd == ToolCmd::kTurnOut ? 1.0 : -1.0;
  const double total_angle =
      step.pitch > 0.0 ? 2.0 * std::numbers::pi * step.travel / step.pitch : 0.0;
  double turned = 0.0;  // as measured: a robot may stop a stroke where its wrist ends
  for (int stroke_index = 0; stroke_index < params_.max_strokes; ++stroke_index) {
    const double remaining = std::max(0.0, total_angle - turned);
    const double angle = std::min(params_.turn_stroke, remaining);
    const Vector3 out =
        sense_ == PlanSense::kDisassembly ? Vector3(step.direction_W) : Vector3(-step.direction_W);
    const double rise = sign * angle / (2.0 * std::numbers::pi) * step.pitch;
    // A right-hand thread comes out turning positively about its out direction; the wrist
    // turns about its own z, which points into the part when it grips from outside.
    const double wrist_angle =
        world_.robot.X_WT.linear().col(2).dot(out) >= 0.0 ? sign * angle : -sign * angle;
    SkillPrimitive turn = base(ApKind::kProcess, "turn", rule, c);
    turn.hm.frame = TaskFrame::kTool;
    turn.hm.control = force_along_z();
    follow_thread(turn);  // the part turns about its own axis, not the TCP's
    turn.hm.F_des[kZ] = params_.follow_force;
    turn.hm.X_WG = rotated_about_own_z(translated(world_.robot.X_WT, out * rise), wrist_angle);
    turn.hm.turn = wrist_angle;  // may exceed π on a wrist that turns that far
    turn.tau = {tool, cmd, sign * params_.turn_stroke, false, 0.0};
    turn.lambda.success = {tool_done()};
    // Turning in, the part is seated where the turn meets its seat: the torque about the axis
    // rises past the thread's running friction (the turned angle alone overshoots when the
    // thread caught lower than its start).
    if (cmd == ToolCmd::kTurnIn)
      turn.lambda.success.push_back(force_above(kRz, params_.seat_torque));
    // Turning out, the part is free where it leaves the line its thread holds it to: the held
    // axes then give way (the thread runs out where it ends, which may come before the turn the
    // model gives when the part was found partly out).
    if (cmd == ToolCmd::kTurnOut) {
      turn.lambda.success.push_back(travelled(std::abs(rise) + kFreeTravel));
    }
    turn.lambda.failure = {tool_fault()};
    // Turning out, the wrist is held to the tool's torque as a screwdriver's clutch is: a
    // thread that holds beyond it (seized) stops the stroke as a torque limit.
    const double max_torque = assembly_.tools()[tool].max_torque;
    if (cmd == ToolCmd::kTurnOut && max_torque > 0.0) {
      turn.lambda.failure.push_back(force_above(kRz, torque_this_try(max_torque)));
    }
    turn.lambda.timeout = params_.timeout_contact + angle / params_.wrist_rate;
    if (!exec(turn, Phase::kProcess, failure)) return false;
    if (result_.log.back().result.process_done) return true;
    turned += result_.log.back().result.turned;
    // Regrip: open, turn the wrist back, close again.
    if (!exec(tool_only("open", tool, ToolCmd::kOpen, c, rule), Phase::kProcess, failure)) {
      return false;
    }
    // A full stroke back (the robot stops where its wrist ends), so the next one is full too.
    const double back_angle = wrist_angle < 0.0 ? params_.turn_stroke : -params_.turn_stroke;
    SkillPrimitive back =
        stroke("rotate_back", rotated_about_own_z(world_.robot.X_WT, back_angle), c, rule);
    back.hm.frame = TaskFrame::kTool;
    back.hm.turn = back_angle;
    back.lambda.timeout += params_.turn_stroke / params_.wrist_rate;
    if (!exec(back, Phase::kProcess, failure)) return false;
    if (!exec(tool_only("grasp", tool, ToolCmd::kClose, c, rule), Phase::kProcess, failure)) {
      return false;
    }
  }
  failure = StepFailure{Phase::kProcess, result_.log.back().ap, result_.log.back().result};
  failure->result.outcome = ApOutcome::kFailed;
  failure->result.signal = ApResult::Signal::kTorqueLimit;
  failure->result.detail = "the thread did not let go within the stroke budget";
  return false;
}

}  // namespace maintbot::skills::internal
