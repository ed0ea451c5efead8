// The interpreter's run of one plan (Interpreter::run): private to maintbot/skills. Its members
// are defined by responsibility in
//   sequence_walker.cpp     the plan loop and the general sequences (4)–(6) with rules (9)–(14)
//   process.cpp             processObj of (4): the process-defined steps of twist, pull, move
//   primitive_factories.cpp the skill primitives AP = ⟨HM, τ, λ⟩ the sequences are built from
//   belief_update.cpp       running one AP and updating the world state from its result
//   recovery.cpp            retries, their re-entry points, letting go, leaving a part out
//   interpreter_geometry.cpp poses the interpreter derives from the model and the belief
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/skills/decomposition.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::skills::internal {

using planning::Mp;
using planning::PlanSense;
using planning::PlanStep;

constexpr int kX = 0, kY = 1, kZ = 2, kRx = 3, kRy = 4, kRz = 5;

// Compliant across the tool axis, in translation and tilt (zero force and torque there), like a
// remote-centre-compliance wrist: a part in a bore, a cap on its thread or a bit in a screw head
// centres and aligns itself instead of binding.
void comply_across_axis(SkillPrimitive& ap);
// The gripper turns a part on its thread: the TCP is held along the axis too (the screwdriver's
// spring-loaded bit is not: it follows the screw on its spring).
void follow_thread(SkillPrimitive& ap);
// Turns the task frame of `ap` (a tcp or tool frame) so that its z is the work direction: the
// axis along which the part moves and across which it complies. into_W is the plan's direction
// (the nominal assembly's) and X_WG_nominal the grasp on the nominal assembly, so the turn is
// taken in the part's own frame and follows the part as perceived. The identity when the work
// runs along the tool axis (a vertical pull or insertion with the tool pointing down).
void along_work(SkillPrimitive& ap, const Pose& X_WG_nominal, const Vector3& into_W);
[[nodiscard]] AxisModes force_along_z();
[[nodiscard]] Predicate pose_reached(const SkillParameters& p);
[[nodiscard]] Predicate force_above(int axis, double threshold);
[[nodiscard]] Predicate travelled(double distance);
[[nodiscard]] Predicate tool_done();
[[nodiscard]] Predicate tool_fault();

// Where a failed manipulation primitive is re-entered.
using Phase = ApPhase;

struct StepFailure {
  Phase phase = Phase::kTool;
  SkillPrimitive ap;
  ApResult result;
};

// One run of a plan: the mutable state of Interpreter::run.
class Session {
 public:
  Session(const Interpreter& interpreter, const model::Assembly& assembly, Executor& executor,
          WorldState& world, double t0, const ApObserver& observer,
          std::optional<model::ToolKind> then_tool)
      : interpreter_(interpreter),
        assembly_(assembly),
        params_(interpreter.parameters()),
        executor_(executor),
        world_(world),
        t_(t0),
        observer_(observer),
        then_tool_(then_tool) {}

  RunResult run(const planning::Plan& initial, const Replanner& replanner);

 private:
  // --- recovery.cpp ------------------------------------------------------------------------------
  bool leave_out(std::size_t c);
  [[nodiscard]] bool rests_on(std::size_t c, const std::vector<std::size_t>& out) const;
  [[nodiscard]] FailureRecord left_out_record(std::size_t c, std::size_t because) const;
  bool execute_step(PlanSense sense, const PlanStep& step, const PlanStep* next, std::size_t index);
  bool let_go_before_moving(const PlanStep& step, const StepFailure& f);
  bool recover(const PlanStep& step, const StepFailure& f, Phase& entry, std::string& what);

  // --- helpers on the state ----------------------------------------------------------------------
  [[nodiscard]] std::optional<std::size_t> tool_index(model::ToolKind kind) const {
    return assembly_.find_tool(kind);
  }
  [[nodiscard]] bool holding(std::size_t c) const { return world_.robot.held_object == c; }
  // The torque limit of this try for a tool of `max_torque`: the first try's fraction of it,
  // raised by each torque-limit retry (recover()).
  [[nodiscard]] double torque_this_try(double max_torque) const {
    return params_.screw_torque_fraction * max_torque * torque_scale_;
  }

  // --- primitive_factories.cpp -------------------------------------------------------------------
  // `rule`: the label of what decided the AP, from the decomposition tables.
  [[nodiscard]] SkillPrimitive base(ApKind kind, std::string name, std::string_view rule,
                                    std::optional<std::size_t> component) const;
  // eq. (7), labelled by rule (11).
  [[nodiscard]] SkillPrimitive rough_pos(const Pose& X_WG, std::optional<std::size_t> c) const;
  [[nodiscard]] SkillPrimitive tool_change(bool get, std::size_t tool, std::string_view rule) const;
  [[nodiscard]] SkillPrimitive stroke(std::string name, const Pose& X_WG, std::size_t c,
                                      std::string_view rule,
                                      std::vector<Predicate> failure = {}) const;
  [[nodiscard]] SkillPrimitive contact(ApKind kind, std::string name, const Pose& X_WG_expected,
                                       double force, double max_travel, std::size_t c,
                                       std::string_view rule) const;
  [[nodiscard]] SkillPrimitive tool_only(std::string name, std::size_t tool, ToolCmd cmd,
                                         std::size_t c, std::string_view rule,
                                         double value = 0.0) const;

  // --- belief_update.cpp -------------------------------------------------------------------------
  bool exec(SkillPrimitive ap, Phase phase, std::optional<StepFailure>& failure);
  void apply(const SkillPrimitive& ap, const ApResult& r);
  bool relocalized(std::size_t component, const Pose& X_WC_observed, bool untouched,
                   PoseSource source);
  void move_with_servo_target(const SkillPrimitive& ap, PoseSource source);

  // --- sequence_walker.cpp -----------------------------------------------------------------------
  // The general sequence (4) of one plan step, from the re-entry phase `entry` on.
  bool run_phases(const PlanStep& step, const PlanStep* next, Phase entry,
                  std::optional<StepFailure>& failure);
  bool run_slot(const Slot& slot, const PlanStep& step, const PlanStep* next, std::size_t tool,
                bool& put_away, std::optional<StepFailure>& failure);
  bool get_tool(std::size_t tool, std::optional<StepFailure>& failure);
  bool put_tool(const PlanStep* next, std::optional<StepFailure>& failure);
  bool get_obj(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure);
  bool approach(const PlanStep& step, std::optional<StepFailure>& failure);
  bool carry_to_storage(std::size_t c, std::optional<StepFailure>& failure);
  bool put_down(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure);
  // Both of the above: the part in the gripper goes to its storage place.
  bool put(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure);

  // --- process.cpp -------------------------------------------------------------------------------
  bool process(const PlanStep& step, std::size_t tool, std::optional<StepFailure>& failure);
  bool turn_strokes(const PlanStep& step, std::size_t tool, ToolCmd cmd, std::size_t c,
                    std::string_view rule, std::optional<StepFailure>& failure);

  // --- interpreter_geometry.cpp ------------------------------------------------------------------
  [[nodiscard]] Pose work_grasp(std::size_t c) const;
  // The grasp on component c where the nominal assembly has it (the frame the plan's directions
  // are given in).
  [[nodiscard]] Pose nominal_grasp(std::size_t c) const;
  [[nodiscard]] Pose pre_pose(const PlanStep& step) const;
  [[nodiscard]] Vector3 step_direction_into(const PlanStep& step) const;
  [[nodiscard]] Pose work_start(const PlanStep& step) const;
  [[nodiscard]] Pose storage_grasp(std::size_t c) const;
  [[nodiscard]] Pose storage_pre_pose(std::size_t c) const;

  using Component = model::Component;

  const Interpreter& interpreter_;
  const model::Assembly& assembly_;
  const SkillParameters& params_;
  Executor& executor_;
  WorldState& world_;
  double t_;
  const ApObserver& observer_;
  std::optional<model::ToolKind> then_tool_;  // the tool the work after this plan starts with
  RunResult result_;
  PlanSense sense_ = PlanSense::kDisassembly;
  std::size_t mp_index_ = 0;
  int attempt_ = 0;
  double torque_scale_ = 1.0;
  bool position_fallback_ = false;  // this MP's servo failed: position control only
  bool servo_again_ = false;        // the last servo corrected the survey from far off
};

}  // namespace maintbot::skills::internal
