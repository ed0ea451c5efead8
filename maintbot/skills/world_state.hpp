// The robot and object states the interpreter keeps (paper section V-D): "has gripper, has
// object, ..." and the component poses after each put. They are what the decision rules
// (9)–(14) are evaluated against, and they are updated after every skill primitive from the
// executor's readings.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::skills {

// Where the current estimate of a component's pose comes from. A perceived pose carries the
// localization error; a verified one was confirmed by visual servoing; a predefined one is a
// pose the cell defines exactly (storage places, the tool rack).
enum class PoseSource { kPrior, kPerceived, kVerified, kPredefined };

enum class ObjectStatus {
  kInPlace,   // assembled where the model says
  kHeld,      // in the gripper or on the screwdriver bit
  kStored,    // put down at its storage pose
  kLoose,     // lying somewhere it was not meant to be (dropped)
  kAbsent,    // not in the cell at all (perception found it missing)
};

struct ObjectState {
  ObjectStatus status = ObjectStatus::kInPlace;
  Pose X_WC = Pose::Identity();  // best estimate of the component's world pose
  PoseSource source = PoseSource::kPrior;
};

struct RobotState {
  std::optional<std::size_t> mounted_tool;  // index into Assembly::tools()
  std::optional<std::size_t> held_object;   // index into Assembly::components()
  Pose X_WT = Pose::Identity();             // TCP pose
  // Pose of the held object relative to the TCP while held.
  Pose X_TO = Pose::Identity();
};

struct WorldState {
  RobotState robot;
  std::vector<ObjectState> objects;  // one per component
  // What the run has learnt of its depth perception's registration: a survey a servo found far
  // off (Session::relocalized) is off for every look that follows too, so each re-localized pose
  // is taken as this times what the look reported (identity until a survey is corrected).
  Pose X_look_correction = Pose::Identity();

  // The nominal state of an assembly: everything in place at its prior pose, nothing mounted.
  [[nodiscard]] static WorldState nominal(const model::Assembly& assembly, const Pose& X_WT_home);
};

// Where a part let go on a support at X_WS (its storage place) comes to rest: its axis and
// height are the support's, where it was let go across (x, y and the turn about the axis stay).
// The pose it was let go at keeps the tilt the wrist gave it while gripping: a plate taken 1.7
// degrees off its housing was let go with one edge 4 mm high, fell flat, and was then taken 4 mm
// low from that belief.
[[nodiscard]] Pose rest_on_support(const Pose& X_released, const Pose& X_WS);

}  // namespace maintbot::skills
