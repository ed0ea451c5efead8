// The run-time interpreter of the paper's section V-D. It walks the symbolic plan (3), and for
// every manipulation primitive expands the general sequence (4), (5) or (6), evaluating the
// decision rules (9)–(14) against the live world state at the moment each slot is reached. Each
// resulting skill primitive is parameterized from the state (poses, tools, features), run on an
// Executor, logged, and the state updated from the executor's readings. Failures are classified
// (planning, sense-and-control, device) and answered by a retry from the right re-entry point or,
// when a component cannot be removed, by asking the planner for a plan around it.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/skills/decomposition.hpp"
#include "maintbot/skills/executor.hpp"
#include "maintbot/skills/primitive.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::skills {

// How the interpreter parameterizes skill primitives. Defaults suit the embedded cell.
struct SkillParameters {
  double approach_distance = 0.10;  // m, stand-off of the pre-pose along the tool axis (the
                                    // wrist camera sees past the tool housing from there)
  double standoff = 0.002;          // m, gap left before force-controlled contact
  double lift_clearance = 0.03;     // m, lift beyond the contact travel after removal
  double engage_force = 10.0;       // N, screwdriver bit on the head
  double engage_travel = 0.012;     // m beyond the stand-off for the bit to find the head: a
                                    // spring-loaded bit gives way by up to 6 mm before it bears
  double follow_force = 3.0;        // N, keeping the bit on a screw that moves
  double insert_force = 10.0;       // N, F_des for insertion (paper: 10, 20, 30 N)
  double place_force = 5.0;         // N, contact detection when putting down
  double place_clearance = 0.01;    // m above a storage place where a put or a screw's pick
                                    // leaves position control for the force-guarded contact
  double pull_guard_force = 40.0;   // N, pulling stops with a failure above this
  double contact_speed = 0.03;      // m/s, cap for position-controlled strokes in contact (pull)
  double position_tolerance = 0.0005;  // m, rule (11) and pose_reached
  double angle_tolerance = 0.01;       // rad
  double feature_tolerance = 1.0;      // px, finePos stop
  double screw_torque_fraction = 0.8;  // first try at this fraction of the tool's max torque
  double torque_boost = 1.25;          // per retry, bounded by the tool's max torque
  double turn_stroke = 3.0;            // rad per gripper turning stroke: the arm's wrist range
                                       // (execution sets it from the last joint's limits)
  double wrist_rate = 1.0;             // rad/s a turning stroke turns at (its time-out grows
                                       // with its angle): execution sets it from the profile's
                                       // angular speed and the last joint's velocity limit
  double seat_torque = 1.5;            // N·m about the axis: a part turned in by the gripper is
                                       // seated (above running friction, below the wrench guard)
  double turn_rate = 2.0 * 3.14159265358979;  // rad/s of the screwdriver spindle
  double survey_correction = 0.01;     // m: a component re-localized this far from its belief
                                       // shows the survey's registration off, not the part
                                       // moved (its noise is ~1 mm): every pose still the
                                       // survey's takes the same correction
  int max_retries = 2;                 // per manipulation primitive
  int max_strokes = 24;                // gripper turning strokes per twist
  int max_replans = 4;
  double timeout_rough = 60.0;  // s
  double timeout_fine = 30.0;
  double timeout_contact = 15.0;
  double timeout_tool = 10.0;
  // Eye-in-hand camera pose in the TCP frame: 6 cm beside the tool axis, 12 cm behind the tip,
  // looking along the tool axis.
  Pose X_TCam = Pose(Eigen::Translation3d(0.06, 0.0, -0.12));
  Pose X_WT_home = Pose::Identity();
  // Per tool of the assembly (index into Assembly::tools()), the camera in that tool's TCP frame;
  // empty entries fall back to X_TCam. A robot sets these from its tool data.
  std::vector<Pose> X_TCam_per_tool;
};

// One executed skill primitive.
struct ApRecord {
  SkillPrimitive ap;
  ApResult result;
  double t_start = 0.0;  // s since the run started
  double t_end = 0.0;
  FailureCause cause = FailureCause::kNone;
  int attempt = 0;       // 0 for the first try of its manipulation primitive
};

struct FailureRecord {
  std::size_t ap_index = 0;  // into RunResult::log
  std::optional<std::size_t> component;
  FailureCause cause = FailureCause::kNone;
  ApResult::Signal signal = ApResult::Signal::kNone;
  std::string detail;
  std::string recovery;  // what the interpreter did about it
  double t = 0.0;
};

struct RunResult {
  bool success = false;  // every manipulation primitive done
  std::string reason;    // why not, when not
  std::vector<ApRecord> log;
  std::vector<FailureRecord> failures;
  ModeTimes times;
  std::vector<std::size_t> unremovable;  // components given up on (disassembly)
  int replans = 0;
};

[[nodiscard]] std::string_view to_string(ApResult::Signal signal);

// Classifies an AP failure into the paper's three error types (section VII-A).
[[nodiscard]] FailureCause classify_failure(const SkillPrimitive& ap, const ApResult& result);

// Asked for a new plan when a component cannot be removed: given the current world and the
// components to treat as immovable, the rest of the task, or nullopt when nothing is left to do.
using Replanner = std::function<std::optional<planning::Plan>(
    const WorldState& world, const std::vector<std::size_t>& unremovable)>;

// A skill primitive about to run.
struct ApStart {
  const SkillPrimitive& ap;
  planning::PlanSense sense;
  ApPhase phase;
  int attempt;        // as ApRecord::attempt
  double t_start;     // as ApRecord::t_start
  std::size_t index;  // its place in RunResult::log
};

// Told about every skill primitive: before it runs, and after the world state has been updated
// from its result, before the next one is decided. The execution journal is one.
struct ApObserver {
  std::function<void(const ApStart&)> started;
  std::function<void(const ApRecord&, const WorldState&)> ended;
};

class Interpreter {
 public:
  Interpreter(const model::Assembly& assembly, SkillParameters parameters = {});

  // Executes `plan` on `executor`, updating `world`. Log times continue from `t0`. The run is a
  // function of the executor's results: given the same results it decides the same primitives,
  // which is how a journaled run is replayed up to where it was interrupted. `then_tool`: the
  // tool the work after this plan starts with; rule (10) keeps it on the flange at the end
  // instead of putting it away (a disassembly followed by its inverse assembly).
  [[nodiscard]] RunResult run(const planning::Plan& plan, Executor& executor, WorldState& world,
                              const Replanner& replanner = {}, double t0 = 0.0,
                              const ApObserver& observer = {},
                              std::optional<model::ToolKind> then_tool = {}) const;

  [[nodiscard]] const SkillParameters& parameters() const { return parameters_; }

  // Geometry the interpreter derives from the model (public for tests and executors).
  // Grasp frame X_CG of a component: its first grasp, or its top face with the tool axis down.
  [[nodiscard]] Pose grasp_frame(std::size_t component) const;
  // The assembled world pose of `component`, following the believed pose of the component it is
  // joined to (so a displaced base carries its parts' targets along).
  [[nodiscard]] Pose assembled_pose(std::size_t component, const WorldState& world) const;
  // The component whose markers guide fine positioning for `component` in `sense`: of the
  // component itself (disassembly only) and the partners it is joined to that stay in place, the
  // one whose markers span the widest (a screw's 5 mm head markers fix its tilt and depth far
  // worse than the 70 mm of the block it sits in, whose CAD pose relative to it is exact).
  [[nodiscard]] std::optional<std::size_t> servo_target(std::size_t component,
                                                        planning::PlanSense sense,
                                                        const WorldState& world) const;
  // The camera pose in the TCP frame with tool `tool` mounted.
  [[nodiscard]] const Pose& camera_in_tcp(std::optional<std::size_t> tool) const;
  // Pinhole projection of a component's markers seen from a camera at X_WCam.
  [[nodiscard]] std::vector<Eigen::Vector2d> project_markers(std::size_t component,
                                                             const Pose& X_WC,
                                                             const Pose& X_WCam) const;

 private:
  const model::Assembly& assembly_;
  SkillParameters parameters_;
};

}  // namespace maintbot::skills
