// The seam between the interpreter and a robot: an Executor runs one skill primitive to its stop
// condition and reports what happened. The simulated cell and a real robot implement it on top of
// the switching controller and the robot interface; NominalExecutor (dry_run.hpp) implements it
// without physics. The interpreter never sees the controller or the robot.
#pragma once

#include <optional>
#include <string>

#include "maintbot/skills/primitive.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::skills {

enum class ApOutcome { kSuccess, kFailed, kTimeout };

// Failure classes of the paper's section VII-A.
enum class FailureCause { kNone, kPlanning, kSenseAndControl, kDevice };

[[nodiscard]] std::string_view to_string(ApOutcome outcome);
[[nodiscard]] std::string_view to_string(FailureCause cause);

// Time spent in each control mode during one AP (DESIGN.md "Time per mode").
struct ModeTimes {
  double path = 0.0;  // all axes position-controlled
  double vsc = 0.0;   // any axis visually servoed
  double ftc = 0.0;   // any axis force-controlled
  double idle = 0.0;  // t_n: no robot motion (tool commands, grasping, calibration)

  [[nodiscard]] double total() const { return path + vsc + ftc + idle; }
  ModeTimes& operator+=(const ModeTimes& o) {
    path += o.path;
    vsc += o.vsc;
    ftc += o.ftc;
    idle += o.idle;
    return *this;
  }
};

struct ApResult {
  ApOutcome outcome = ApOutcome::kSuccess;
  // What the executor observed when the AP failed (e.g. "torque limit 3.0 N·m reached"); the
  // interpreter classifies it.
  enum class Signal {
    kNone,
    kGoalNotReached,    // position goal not reached (blocked, path)
    kFeaturesLost,      // visual servoing lost or never saw the features
    kForceLimit,        // contact force above the guard (jam, collision)
    kContactNotFound,   // expected contact never came (place, engage)
    kTorqueLimit,       // screw needs more torque than the tool has
    kCamOut,            // screwdriver bit slipped off the head
    kGraspLost,         // the object is not (or no longer) held
    kToolChangerFault,  // the tool did not lock or unlock
    kNoPath,            // the path planner found no collision-free path
  } signal = Signal::kNone;
  std::string detail;
  ModeTimes times;
  // Readings after the AP: the executor's view of the robot and of the object it worked on.
  Pose X_WT = Pose::Identity();
  std::optional<std::size_t> mounted_tool;
  std::optional<std::size_t> held_object;
  std::optional<Pose> X_WC_observed;  // the AP's component, when the AP measured or moved it
  // The AP's component came free of its thread or bore (unscrewing, pulling), or was seated
  // (screwing in, inserting): the process step reached its goal.
  bool process_done = false;
  // rad the wrist turned the held part about the tool axis (a gripper turning stroke), as its
  // last joint measured it: it may exceed π, and it stops short where the wrist's range ends.
  double turned = 0.0;
  // s of `times` the executor spent looking for a component again after the signal (a
  // re-localization's side trip): the failure was seen that long before the AP ended.
  double look_s = 0.0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Runs `ap` until its stop condition. `world` is the interpreter's current belief.
  [[nodiscard]] virtual ApResult execute(const SkillPrimitive& ap, const WorldState& world) = 0;
  // Looks at a component again where it stands (a fresh localization, no motion); nullopt when
  // this executor cannot or the component is not seen. The interpreter asks when a component
  // turned out far from where the survey put it: the survey's other poses are then in doubt.
  [[nodiscard]] virtual std::optional<Pose> look_again(std::size_t /*component*/,
                                                       const WorldState& /*world*/) {
    return std::nullopt;
  }
};

}  // namespace maintbot::skills
