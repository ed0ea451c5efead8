// What a trial's replay shows (issue 22): the bodies' motion recorded by the simulator
// (sim::Recording), the timeline of skill primitives with their control modes, and the events.
// Times are the robot's clock (s of simulated time since the cell started).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/sim/recording.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::experiments {

struct TimelineEntry {
  double t_start = 0.0;
  double t_end = 0.0;
  std::string stage;      // survey | disassembly | assembly
  std::string primitive;  // getTool, roughPos, finePos, engage, turn, ...
  std::string component;
  std::string tool;
  std::string mode;     // path | vsc | ftc | idle: how its time counts (DESIGN.md, "Time per mode")
  std::string axes;     // the per-axis modes, "(pos pos ftc pos pos pos)"
  std::string outcome;  // success, or the signal it failed with
};

struct TimelineEvent {
  double t = 0.0;
  std::string component;
  std::string cause;
  std::string signal;
  std::string detail;
  std::string recovery;
};

struct TrialReplay {
  sim::Recording recording;
  double t_execution_start = 0.0;  // after the survey
  std::vector<TimelineEntry> timeline;
  std::vector<TimelineEvent> events;
};

// Writes the timeline of one interpreter run into `replay` as it goes: the observer it returns
// notes each primitive's start and end on `robot`'s clock, then calls `also` (the journal's).
[[nodiscard]] skills::ApObserver timeline_observer(const model::Assembly& assembly,
                                                   const robot::RobotInterface& robot,
                                                   std::string stage, TrialReplay& replay,
                                                   skills::ApObserver also = {});

}  // namespace maintbot::experiments
