#include "maintbot/experiments/trial_replay.hpp"

#include <utility>

namespace maintbot::experiments {
namespace {

std::string mode_of(const skills::AxisModes& modes) {
  if (skills::uses_mode(modes, skills::ControlMode::kVsc)) return "vsc";
  if (skills::uses_mode(modes, skills::ControlMode::kFtc)) return "ftc";
  return skills::moves(modes) ? "path" : "idle";
}

}  // namespace

skills::ApObserver timeline_observer(const model::Assembly& assembly,
                                     const robot::RobotInterface& robot, std::string stage,
                                     TrialReplay& replay, skills::ApObserver also) {
  skills::ApObserver observer;
  observer.started = [&assembly, &robot, &replay, stage,
                      started = std::move(also.started)](const skills::ApStart& start) {
    const skills::SkillPrimitive& ap = start.ap;
    TimelineEntry entry;
    entry.t_start = robot.time_s();
    entry.t_end = entry.t_start;
    entry.stage = stage;
    entry.primitive = ap.name;
    if (ap.component) entry.component = assembly.component(*ap.component).name;
    if (ap.tau.tool) entry.tool = assembly.tools()[*ap.tau.tool].name;
    entry.mode = mode_of(ap.hm.control);
    entry.axes = skills::describe(ap.hm.control);
    replay.timeline.push_back(std::move(entry));
    if (started) started(start);
  };
  observer.ended = [&robot, &replay, ended = std::move(also.ended)](
                       const skills::ApRecord& record, const skills::WorldState& world) {
    if (!replay.timeline.empty()) {
      TimelineEntry& entry = replay.timeline.back();
      entry.t_end = robot.time_s();
      entry.outcome =
          record.result.outcome == skills::ApOutcome::kSuccess
              ? "success"
              : (record.result.outcome == skills::ApOutcome::kTimeout ? "timeout: " : "failed: ") +
                    std::string(skills::to_string(record.result.signal));
    }
    if (ended) ended(record, world);
  };
  return observer;
}

}  // namespace maintbot::experiments
