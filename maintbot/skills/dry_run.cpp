#include "maintbot/skills/dry_run.hpp"

#include <cmath>
#include <numbers>

namespace maintbot::skills {

double thread_turns(const model::Assembly& assembly, std::size_t component) {
  for (std::size_t k : assembly.contacts_of(component)) {
    const model::Contact& c = assembly.contact(k);
    if (c.type == model::ContactType::kScrewed) return c.thread_length / c.pitch;
  }
  return 0.0;
}

NominalExecutor::NominalExecutor(const model::Assembly& assembly, NominalTiming timing)
    : assembly_(assembly), timing_(timing) {}

ApResult NominalExecutor::execute(const SkillPrimitive& ap, const WorldState& world) {
  ApResult r;
  r.X_WT = world.robot.X_WT;
  r.mounted_tool = world.robot.mounted_tool;
  r.held_object = world.robot.held_object;
  const std::size_t index = count_++;
  if (script_) {
    if (std::optional<ApResult> scripted = script_(index, ap)) {
      scripted->X_WT = r.X_WT;
      scripted->mounted_tool = r.mounted_tool;
      scripted->held_object = scripted->held_object ? scripted->held_object : r.held_object;
      if (scripted->signal == ApResult::Signal::kGraspLost) scripted->held_object.reset();
      if (scripted->times.total() == 0.0) scripted->times.idle = timing_.tool_duration;
      return *scripted;
    }
  }

  // The motion: every goal is reached.
  const double distance = translation_distance(world.robot.X_WT, ap.hm.X_WG);
  const double angle = turn_angle(ap.hm, world.robot.X_WT);
  if (moves(ap.hm.control)) {
    r.X_WT = ap.hm.X_WG;
    if (uses_mode(ap.hm.control, ControlMode::kVsc)) {
      r.times.vsc = timing_.fine_duration;
    } else if (uses_mode(ap.hm.control, ControlMode::kFtc)) {
      r.times.ftc = distance / timing_.contact_speed + 0.2;
    } else {
      r.times.path = std::max(distance / timing_.linear_speed, angle / timing_.angular_speed) + 0.5;
    }
  }

  // The tool command.
  switch (ap.tau.cmd) {
    case ToolCmd::kAttach: r.mounted_tool = ap.tau.tool; break;
    case ToolCmd::kDetach: r.mounted_tool.reset(); break;
    case ToolCmd::kClose: r.held_object = ap.component; break;
    case ToolCmd::kOpen: r.held_object.reset(); break;
    case ToolCmd::kUnscrew:
    case ToolCmd::kScrew: {
      // Turning at the spindle rate for the thread's length; the bit holds the screw after.
      const double turns = ap.component ? thread_turns(assembly_, *ap.component) : 0.0;
      r.times.ftc = turns * 2.0 * std::numbers::pi / timing_.spindle_rate + 0.2;
      r.held_object = ap.tau.cmd == ToolCmd::kUnscrew ? ap.component : std::nullopt;
      if (ap.tau.cmd == ToolCmd::kScrew) r.held_object = world.robot.held_object;
      r.process_done = true;
      break;
    }
    case ToolCmd::kTurnOut:
    case ToolCmd::kTurnIn: {
      // The thread lets go (or seats) once the strokes add up to its length in turns.
      turned_angle_ += angle;
      r.turned = angle;
      r.times.ftc = angle / timing_.wrist_rate + 0.2;
      const double thread_angle = ap.component ? thread_turns(assembly_, *ap.component) * 2.0 * std::numbers::pi : 0.0;
      r.process_done = turned_angle_ >= thread_angle - 1e-6;
      if (r.process_done) turned_angle_ = 0.0;
      break;
    }
    case ToolCmd::kNone:
    case ToolCmd::kCalibrate: break;
  }
  if (ap.tau.cmd != ToolCmd::kNone && ap.tau.cmd != ToolCmd::kUnscrew &&
      ap.tau.cmd != ToolCmd::kScrew && ap.tau.cmd != ToolCmd::kTurnOut &&
      ap.tau.cmd != ToolCmd::kTurnIn) {
    r.times.idle += timing_.tool_duration;
  }
  if (r.held_object) {
    // The held object moves rigidly with the TCP.
    // A newly held object keeps its pose relative to the TCP where it was taken: at the end of
    // the AP for a grasp, at its start for a screw the bit carries out of its thread.
    const Pose& X_WT_grasp = ap.tau.cmd == ToolCmd::kUnscrew ? world.robot.X_WT : r.X_WT;
    const Pose X_TO = world.robot.held_object == r.held_object
                          ? world.robot.X_TO
                          : X_WT_grasp.inverse() * world.objects[*r.held_object].X_WC;
    r.X_WC_observed = r.X_WT * X_TO;
  }
  return r;
}

}  // namespace maintbot::skills
