// Skill primitives of the paper's section V-A: AP := ⟨HM, τ, λ⟩ (eq. 2). A hybrid move HM names
// a task frame TF ∈ {world, tcp, tool_i, rgbd}, a control mode per Cartesian axis
// ∈ {pos, ftc, vsc} and the set-points d; τ = ⟨tool, cmd⟩ is a tool command; λ is the stop
// condition over sensor predicates. Plain data: the interpreter builds them, an Executor runs them.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/core/task_frame.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::skills {

using TaskFrame = maintbot::TaskFrame;  // core/task_frame.hpp
using maintbot::to_string;
// kNone: the axis is not commanded (zero velocity), as in a pure tool command.
enum class ControlMode { kNone, kPos, kFtc, kVsc };

// Tool commands τ.cmd. Tool-changer commands take the tool named in ToolCommand::tool.
enum class ToolCmd {
  kNone,
  kAttach,     // lock the tool changer on the tool in front of it
  kDetach,     // release the tool into its rack slot
  kOpen,       // gripper: open (release the object)
  kClose,      // gripper: close on the object
  kUnscrew,    // screwdriver: turn out (counter-clockwise)
  kScrew,      // screwdriver: turn in (clockwise) up to the torque limit
  kTurnOut,    // gripper + wrist: turn the held object counter-clockwise (one stroke)
  kTurnIn,     // gripper + wrist: turn it clockwise (one stroke)
  kCalibrate,  // zero the force/torque sensor bias
};

[[nodiscard]] std::string_view to_string(ControlMode mode);
[[nodiscard]] std::string_view to_string(ToolCmd cmd);

using AxisModes = std::array<ControlMode, 6>;  // x y z α β γ of the task frame

struct HybridMove {
  TaskFrame frame = TaskFrame::kWorld;
  AxisModes control{};  // all kNone
  // The task frame's axes in the frame TF names: the identity, or turned so that its z is the
  // work direction where that is not the tool axis (control::Setpoint::R_FK).
  Rotation R_FK = Rotation::Identity();
  Pose X_WG = Pose::Identity();  // pos set-point: goal pose of the TCP in the world
  Wrench F_des = Wrench::Zero();  // ftc set-point, in the task frame
  // Relative motion set-point for pos axes when the frame is tcp/tool: the TCP moves by X_TD
  // (its own frame) from where the AP starts. Used for approach and retract strokes.
  std::optional<Pose> X_TD;
  // vsc set-point: desired image positions (px) of the target component's markers.
  std::vector<Eigen::Vector2d> features_des;
  std::optional<std::size_t> vsc_component;  // whose markers are servoed
  double speed = 0.0;                        // m/s cap for pos motion (0: the executor's default)
  // rad the TCP turns about its own z on the way to X_WG, where that may exceed ±π (a wrist
  // stroke or its way back: a pose cannot tell a turn of 4 rad from one of −2.28 rad); 0: the
  // shortest way.
  double turn = 0.0;
  // ftc axes along which the TCP is held by a rigid constraint (a grasped part in its thread or
  // bore, a bit in a screw head): the executor runs them with its in-contact admittance, which
  // stays stable against a stiff environment where the free-space law would ring.
  std::array<bool, 6> held{};
};

struct ToolCommand {
  std::optional<std::size_t> tool;  // index into Assembly::tools(); nullopt = "/"
  ToolCmd cmd = ToolCmd::kNone;
  double value = 0.0;  // cmd-specific: torque limit (N·m) for screwing, stroke angle (rad)
  // false: the command runs while the hybrid move runs (turning a screw); true: it is issued
  // once the move's stop condition holds (attach at the rack, open after placing).
  bool at_end = false;
  double angle = 0.0;  // rad the screwdriver turns (unscrewing: the thread's turns); 0 = until seated
};

// One sensor predicate of a stop condition.
enum class PredicateKind {
  kPoseReached,     // TCP within `tolerance` m (and `angle_tolerance` rad) of the pos goal
  kFeatureError,    // max image feature error below `tolerance` px
  kForceAbove,      // |F| along `axis` of the task frame above `threshold` N
  kForceBelow,      // |F| along `axis` below `threshold` N
  kForceDrop,       // |F| along `axis` fell by more than `threshold` N below its peak
  kTravelled,       // TCP moved more than `tolerance` m since the AP started
  kToolDone,        // the tool reports its command finished
  kToolFault,       // the tool reports a fault (torque limit, slip)
};

struct Predicate {
  PredicateKind kind = PredicateKind::kPoseReached;
  int axis = 2;             // 0..5 of the task frame (force predicates)
  double threshold = 0.0;   // N or N·m
  double tolerance = 0.0;   // m or px
  double angle_tolerance = 0.0;  // rad
};

// λ: the AP ends when any `success` predicate holds (all of them if `all_of`), or with a
// failure when any `failure` predicate holds, or with a failure after `timeout` seconds.
struct StopCondition {
  std::vector<Predicate> success;
  bool all_of = false;
  std::vector<Predicate> failure;
  double timeout = 10.0;  // s; every AP carries one
};

[[nodiscard]] std::string describe(const Predicate& p);
[[nodiscard]] std::string describe(const StopCondition& stop);

// Which of the paper's APs this is; process steps carry their own names.
enum class ApKind {
  kGetTool,
  kPutTool,
  kGetObj,
  kRoughPos,
  kFinePos,
  kPutObj,
  kRelease,  // the release move after putting an object down, (6)'s trailing move
  kProcess,  // a processObj step; `name` says which
};

[[nodiscard]] std::string_view to_string(ApKind kind);

struct SkillPrimitive {
  ApKind kind = ApKind::kRoughPos;
  std::string name;  // "getTool", "roughPos", ..., or the process step ("engage", "turn", ...)
  HybridMove hm;
  ToolCommand tau;
  StopCondition lambda;
  std::string rule;  // what decided this AP: "(9)", "(11)", "(4) processObj twist", ...
  std::optional<std::size_t> component;  // the component it works on, if any
  std::size_t mp_index = 0;              // the plan step it came from
};

// The control modes as the paper prints them: "(pos pos ftc pos pos pos)".
[[nodiscard]] std::string describe(const AxisModes& modes);

// Any axis under vision / force control (time accounting of DESIGN.md).
[[nodiscard]] bool uses_mode(const AxisModes& modes, ControlMode mode);
[[nodiscard]] bool moves(const AxisModes& modes);

// rad the TCP turns from X_WT to the move's goal: its `turn` where it gives one (beyond π for a
// wrist stroke), else the rotation between the two poses.
[[nodiscard]] double turn_angle(const HybridMove& hm, const Pose& X_WT);

inline AxisModes all_axes(ControlMode mode) { return {mode, mode, mode, mode, mode, mode}; }

}  // namespace maintbot::skills
