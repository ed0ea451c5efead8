#include "maintbot/skills/interpreter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "maintbot/skills/rules.hpp"

namespace maintbot::skills {

std::string_view to_string(ApOutcome outcome) {
  switch (outcome) {
    case ApOutcome::kSuccess: return "success";
    case ApOutcome::kFailed: return "failed";
    case ApOutcome::kTimeout: return "timeout";
  }
  return "?";
}

std::string_view to_string(FailureCause cause) {
  switch (cause) {
    case FailureCause::kNone: return "none";
    case FailureCause::kPlanning: return "planning";
    case FailureCause::kSenseAndControl: return "sense_and_control";
    case FailureCause::kDevice: return "device";
  }
  return "?";
}

std::string_view to_string(ApResult::Signal signal) {
  using S = ApResult::Signal;
  switch (signal) {
    case S::kNone: return "none";
    case S::kGoalNotReached: return "goal_not_reached";
    case S::kFeaturesLost: return "features_lost";
    case S::kForceLimit: return "force_limit";
    case S::kContactNotFound: return "contact_not_found";
    case S::kTorqueLimit: return "torque_limit";
    case S::kCamOut: return "cam_out";
    case S::kGraspLost: return "grasp_lost";
    case S::kToolChangerFault: return "tool_changer_fault";
    case S::kNoPath: return "no_path";
  }
  return "?";
}

std::string_view to_string(ApPhase phase) {
  switch (phase) {
    case ApPhase::kTool: return "tool";
    case ApPhase::kGetObj: return "get_obj";
    case ApPhase::kMove: return "move";
    case ApPhase::kProcess: return "process";
    case ApPhase::kPut: return "put";
    case ApPhase::kPutTool: return "put_tool";
  }
  return "?";
}

FailureCause classify_failure(const SkillPrimitive& ap, const ApResult& result) {
  using S = ApResult::Signal;
  if (result.outcome == ApOutcome::kSuccess) return FailureCause::kNone;
  switch (result.signal) {
    case S::kNoPath: return FailureCause::kPlanning;
    case S::kGoalNotReached:
    case S::kFeaturesLost:
    case S::kForceLimit:
    case S::kContactNotFound: return FailureCause::kSenseAndControl;
    case S::kTorqueLimit:
    case S::kCamOut:
    case S::kGraspLost:
    case S::kToolChangerFault: return FailureCause::kDevice;
    case S::kNone: break;
  }
  // A time-out without a signal: the tool did not finish (device) or the motion did not converge.
  const bool tool_ap = ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool ||
                       (!moves(ap.hm.control) && ap.tau.cmd != ToolCmd::kNone);
  return tool_ap ? FailureCause::kDevice : FailureCause::kSenseAndControl;
}

namespace {

using planning::Mp;
using planning::PlanSense;
using planning::PlanStep;

constexpr int kX = 0, kY = 1, kZ = 2, kRx = 3, kRy = 4, kRz = 5;

// Compliant across the tool axis, in translation and tilt (zero force and torque there), like a
// remote-centre-compliance wrist: a part in a bore, a cap on its thread or a bit in a screw head
// centres and aligns itself instead of binding.
void comply_across_axis(SkillPrimitive& ap) {
  for (const int axis : {kX, kY, kRx, kRy}) {
    ap.hm.control[static_cast<std::size_t>(axis)] = ControlMode::kFtc;
    ap.hm.held[static_cast<std::size_t>(axis)] = true;
  }
}

// The gripper turns a part on its thread: the TCP is held along the axis too (the screwdriver's
// spring-loaded bit is not: it follows the screw on its spring).
void follow_thread(SkillPrimitive& ap) {
  comply_across_axis(ap);
  ap.hm.held[static_cast<std::size_t>(kZ)] = true;
}

AxisModes force_along_z() {
  AxisModes m = all_axes(ControlMode::kPos);
  m[kZ] = ControlMode::kFtc;
  return m;
}

Predicate pose_reached(const SkillParameters& p) {
  return {PredicateKind::kPoseReached, kZ, 0.0, p.position_tolerance, p.angle_tolerance};
}

Predicate force_above(int axis, double threshold) {
  return {PredicateKind::kForceAbove, axis, threshold, 0.0, 0.0};
}

Predicate travelled(double distance) {
  return {PredicateKind::kTravelled, kZ, 0.0, distance, 0.0};
}

Predicate tool_done() { return {PredicateKind::kToolDone, kZ, 0.0, 0.0, 0.0}; }
Predicate tool_fault() { return {PredicateKind::kToolFault, kZ, 0.0, 0.0, 0.0}; }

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
      : in_(interpreter),
        a_(assembly),
        p_(interpreter.parameters()),
        executor_(executor),
        world_(world),
        t_(t0),
        observer_(observer),
        then_tool_(then_tool) {}

  RunResult run(const planning::Plan& initial, const Replanner& replanner) {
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
        if (replanner && result_.replans < p_.max_replans) {
          ++result_.replans;
          if (!result_.failures.empty()) {
            result_.failures.back().recovery +=
                fmt::format("; replanned around '{}'", a_.component(c).name);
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
        names += fmt::format("{}'{}'", names.empty() ? "" : ", ", a_.component(c).name);
      }
      result_.reason = names.empty() ? "a manipulation primitive failed after its retries"
                                     : fmt::format("could not remove {}", names);
    }
    return std::move(result_);
  }

 private:
  // Assembly gave up on `c`: a part still held goes back to its storage place. False when the
  // robot cannot let go of it there.
  bool leave_out(std::size_t c) {
    if (!holding(c)) return true;
    const std::optional<std::size_t> tool = world_.robot.mounted_tool;
    std::optional<StepFailure> failure;
    if (tool && put(c, *tool, failure)) {
      if (!result_.failures.empty()) result_.failures.back().recovery += "; put back in storage";
      return true;
    }
    result_.reason =
        fmt::format("'{}' could not be assembled nor put back in storage", a_.component(c).name);
    return false;
  }

  // Whether `c` touches a component that stays out (it would be assembled onto nothing).
  [[nodiscard]] bool rests_on(std::size_t c, const std::vector<std::size_t>& out) const {
    for (const std::size_t k : a_.contacts_of(c)) {
      const std::size_t other = a_.contact(k).other(c);
      if (std::find(out.begin(), out.end(), other) != out.end()) return true;
    }
    return false;
  }

  FailureRecord left_out_record(std::size_t c, std::size_t because) const {
    FailureRecord rec;
    rec.ap_index = result_.log.empty() ? 0 : result_.log.size() - 1;
    rec.component = c;
    rec.cause = FailureCause::kPlanning;
    rec.signal = ApResult::Signal::kGoalNotReached;
    rec.detail = fmt::format("goes onto '{}', which stays out", a_.component(because).name);
    rec.recovery = "left out";
    rec.t = t_;
    return rec;
  }

  // --- helpers on the state -------------------------------------------------------------------
  [[nodiscard]] std::optional<std::size_t> tool_index(model::ToolKind kind) const {
    return a_.find_tool(kind);
  }
  [[nodiscard]] bool holding(std::size_t c) const { return world_.robot.held_object == c; }
  // The torque limit of this try for a tool of `max_torque`: the first try's fraction of it,
  // raised by each torque-limit retry (recover()).
  [[nodiscard]] double torque_this_try(double max_torque) const {
    return p_.screw_torque_fraction * max_torque * torque_scale_;
  }
  [[nodiscard]] Pose work_grasp(std::size_t c) const {
    return world_.objects[c].X_WC * in_.grasp_frame(c);
  }

  // --- AP factories -----------------------------------------------------------------------------
  SkillPrimitive base(ApKind kind, std::string name, std::string rule,
                      std::optional<std::size_t> component) const {
    SkillPrimitive ap;
    ap.kind = kind;
    ap.name = std::move(name);
    ap.rule = std::move(rule);
    ap.component = component;
    ap.mp_index = mp_index_;
    return ap;
  }

  SkillPrimitive rough_pos(const Pose& X_WG, std::optional<std::size_t> c, std::string rule) const {
    // eq. (7): TF = world, all axes pos, d = the goal pose, λ = p_g reached.
    SkillPrimitive ap = base(ApKind::kRoughPos, "roughPos", std::move(rule), c);
    ap.hm.frame = TaskFrame::kWorld;
    ap.hm.control = all_axes(ControlMode::kPos);
    ap.hm.X_WG = X_WG;
    ap.lambda.success = {pose_reached(p_)};
    ap.lambda.timeout = p_.timeout_rough;
    return ap;
  }

  SkillPrimitive tool_change(bool get, std::size_t tool, std::string rule) const {
    SkillPrimitive ap = base(get ? ApKind::kGetTool : ApKind::kPutTool,
                             get ? "getTool" : "putTool", std::move(rule), std::nullopt);
    ap.hm.frame = TaskFrame::kWorld;
    ap.hm.control = all_axes(ControlMode::kPos);
    ap.hm.X_WG = a_.tools()[tool].X_WR;
    ap.tau = {tool, get ? ToolCmd::kAttach : ToolCmd::kDetach, 0.0, true, 0.0};
    ap.lambda.success = {tool_done()};
    ap.lambda.failure = {tool_fault()};
    ap.lambda.timeout = p_.timeout_rough + p_.timeout_tool;
    return ap;
  }

  // A straight stroke of the TCP to X_WG in the tool frame, all axes position-controlled.
  SkillPrimitive stroke(std::string name, const Pose& X_WG, std::size_t c, std::string rule,
                        std::vector<Predicate> failure = {}) const {
    SkillPrimitive ap = base(ApKind::kProcess, std::move(name), std::move(rule), c);
    ap.hm.frame = TaskFrame::kTcp;
    ap.hm.control = all_axes(ControlMode::kPos);
    ap.hm.X_WG = X_WG;
    ap.lambda.success = {pose_reached(p_)};
    ap.lambda.failure = std::move(failure);
    ap.lambda.timeout = p_.timeout_contact;
    return ap;
  }

  // Force-controlled motion along the tool axis until contact: z ftc at `force`, x y and the
  // rotations held in position.
  SkillPrimitive contact(ApKind kind, std::string name, const Pose& X_WG_expected, double force,
                         double max_travel, std::size_t c, std::string rule) const {
    SkillPrimitive ap = base(kind, std::move(name), std::move(rule), c);
    ap.hm.frame = TaskFrame::kTool;
    ap.hm.control = force_along_z();
    ap.hm.X_WG = X_WG_expected;
    ap.hm.F_des[kZ] = force;
    ap.lambda.success = {force_above(kZ, 0.8 * force)};
    ap.lambda.failure = {travelled(max_travel)};
    ap.lambda.timeout = p_.timeout_contact;
    return ap;
  }

  SkillPrimitive tool_only(std::string name, std::size_t tool, ToolCmd cmd, std::size_t c,
                           std::string rule, double value = 0.0) const {
    SkillPrimitive ap = base(ApKind::kProcess, std::move(name), std::move(rule), c);
    ap.hm.frame = TaskFrame::kTcp;
    ap.hm.X_WG = world_.robot.X_WT;
    ap.tau = {tool, cmd, value, false, 0.0};
    ap.lambda.success = {tool_done()};
    ap.lambda.failure = {tool_fault()};
    ap.lambda.timeout = p_.timeout_tool;
    return ap;
  }

  // --- execution ---------------------------------------------------------------------------------
  // Runs one AP, logs it and updates the world state. Returns false (and fills `failure`) when
  // the AP did not succeed.
  bool exec(SkillPrimitive ap, Phase phase, std::optional<StepFailure>& failure) {
    if (observer_.started) {
      observer_.started({ap, sense_, phase, attempt_, t_, result_.log.size()});
    }
    const ApResult r = executor_.execute(ap, world_);
    ApRecord rec;
    rec.ap = std::move(ap);
    rec.result = r;
    rec.t_start = t_;
    t_ += r.times.total();
    rec.t_end = t_;
    rec.attempt = attempt_;
    rec.cause = classify_failure(rec.ap, r);
    result_.times += r.times;
    apply(rec.ap, r);
    result_.log.push_back(rec);
    if (observer_.ended) observer_.ended(result_.log.back(), world_);
    if (r.outcome == ApOutcome::kSuccess) return true;
    failure = StepFailure{phase, rec.ap, r};
    return false;
  }

  // World-state update after an AP, from the executor's readings (section V-D).
  void apply(const SkillPrimitive& ap, const ApResult& r) {
    RobotState& robot = world_.robot;
    const std::optional<std::size_t> held_before = robot.held_object;
    robot.X_WT = r.X_WT;
    robot.mounted_tool = r.mounted_tool;
    robot.held_object = r.held_object;
    if (r.held_object && r.held_object != held_before) {  // grasped
      ObjectState& o = world_.objects[*r.held_object];
      if (r.X_WC_observed) o.X_WC = *r.X_WC_observed;
      robot.X_TO = robot.X_WT.inverse() * o.X_WC;
      if (robot.mounted_tool &&
          a_.tools()[*robot.mounted_tool].kind == model::ToolKind::kScrewdriver) {
        // A screw on the bit sits in its recess, on the bit's axis, wherever it was believed
        // (a belief 2 mm off was stored 2 mm off and the bit missed it there).
        robot.X_TO.translation().x() = 0.0;
        robot.X_TO.translation().y() = 0.0;
      }
      o.status = ObjectStatus::kHeld;
    }
    if (held_before && held_before != r.held_object) {  // released
      ObjectState& o = world_.objects[*held_before];
      o.X_WC = r.X_WC_observed && ap.component == held_before ? *r.X_WC_observed
                                                              : robot.X_WT * robot.X_TO;
      const bool intended = ap.tau.cmd == ToolCmd::kOpen && ap.component == held_before;
      o.status = !intended ? ObjectStatus::kLoose
                 : ap.kind == ApKind::kPutObj ? ObjectStatus::kStored
                                              : ObjectStatus::kInPlace;
      o.source = o.status == ObjectStatus::kStored ? PoseSource::kPredefined : PoseSource::kPerceived;
      if (o.status == ObjectStatus::kStored && a_.component(*held_before).X_WS) {
        o.X_WC = rest_on_support(o.X_WC, *a_.component(*held_before).X_WS);
      }
      if (o.status == ObjectStatus::kInPlace && sense_ == PlanSense::kAssembly) {
        o.source = PoseSource::kVerified;
      }
    }
    if (robot.held_object) {
      world_.objects[*robot.held_object].X_WC = robot.X_WT * robot.X_TO;
    }
    if (ap.kind == ApKind::kFinePos && r.outcome == ApOutcome::kSuccess && ap.hm.vsc_component) {
      // The features match at the pre-pose: the servoed component sits where the TCP says.
      const ObjectState& o = world_.objects[*ap.hm.vsc_component];
      const Pose X_CPre = o.X_WC.inverse() * ap.hm.X_WG;
      servo_again_ = relocalized(*ap.hm.vsc_component, robot.X_WT * X_CPre.inverse(), true,
                                 PoseSource::kVerified);
      move_with_servo_target(ap, servo_again_ ? PoseSource::kPerceived : PoseSource::kVerified);
    } else if (ap.kind == ApKind::kFinePos && ap.hm.vsc_component && r.X_WC_observed) {
      // The servo lost its markers and the executor re-localized the component they belong to
      // (issue 9: the fall-back to position control goes on this pose); the component worked
      // on, in place on it, moves with it.
      relocalized(*ap.hm.vsc_component, *r.X_WC_observed, true, PoseSource::kPerceived);
      move_with_servo_target(ap, PoseSource::kPerceived);
    } else if (r.X_WC_observed && ap.component && !robot.held_object && !held_before) {
      // Looked for after a grasp closed on nothing: the part may have been pushed.
      relocalized(*ap.component, *r.X_WC_observed, false, PoseSource::kPerceived);
    }
  }

  // A component was looked at again (re-localized, or its markers matched by the servo). Found
  // in place, untouched by the arm, far from where the survey put it, it is the survey that was
  // off (a registration error is common to all it localized: the issue-9 localization fault
  // moves every pose 60 mm), so every pose still the survey's takes the same correction; within
  // the survey's noise only this component's belief changes. The correction is the work piece's
  // on the table, across it and about the vertical: a servo that closed from that far may match
  // its markers with the camera tilted a few degrees (4° and 7 mm off seen on the panel), which
  // it would carry across the part; the next servo, from near, fixes the tilt. Each pose so
  // corrected is looked at again where the executor can (a turn of a degree left in the
  // correction put the valve's screws 1.2 mm off, beyond the bit's reach). Returns whether the
  // survey was corrected.
  bool relocalized(std::size_t component, const Pose& X_WC_observed, bool untouched,
                   PoseSource source) {
    ObjectState& o = world_.objects[component];
    const bool from_survey =
        untouched && o.source == PoseSource::kPerceived && o.status == ObjectStatus::kInPlace;
    const bool gross = translation_distance(o.X_WC, X_WC_observed) > p_.survey_correction;
    if (!from_survey || !gross) {
      o.X_WC = X_WC_observed;
      o.source = source;
      return false;
    }
    const Eigen::Matrix3d R = X_WC_observed.linear() * o.X_WC.linear().transpose();
    const double yaw = std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
    Pose correction = Pose::Identity();
    correction.linear() = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
    Vector3 shift = X_WC_observed.translation() - correction.linear() * o.X_WC.translation();
    shift.z() = 0.0;
    correction.translation() = shift;
    for (std::size_t j = 0; j < world_.objects.size(); ++j) {
      ObjectState& other = world_.objects[j];
      if (other.status != ObjectStatus::kInPlace || other.source != PoseSource::kPerceived) {
        continue;
      }
      // Looked at again where the correction says it stands; without a fresh look, corrected.
      const Pose X_guess = correction * other.X_WC;
      other.X_WC = X_guess;
      const std::optional<Pose> seen = executor_.look_again(j, world_);
      if (seen && translation_distance(*seen, X_guess) < p_.survey_correction) other.X_WC = *seen;
    }
    return true;
  }

  // The finePos servoed on a partner of its component, whose pose was just updated: the
  // component, if still in place, sits where the CAD puts it on that partner.
  void move_with_servo_target(const SkillPrimitive& ap, PoseSource source) {
    const std::size_t target = *ap.hm.vsc_component;
    if (!ap.component || *ap.component == target ||
        world_.objects[*ap.component].status != ObjectStatus::kInPlace) {
      return;
    }
    const Pose X_TC = a_.X_WC(target).inverse() * a_.X_WC(*ap.component);
    world_.objects[*ap.component].X_WC = world_.objects[target].X_WC * X_TC;
    world_.objects[*ap.component].source = source;
  }

  // --- the general sequences ------------------------------------------------------------------
  bool execute_step(PlanSense sense, const PlanStep& step, const PlanStep* next,
                    std::size_t index) {
    sense_ = sense;
    mp_index_ = index;
    Phase entry = Phase::kTool;
    torque_scale_ = 1.0;
    position_fallback_ = false;
    for (attempt_ = 0; attempt_ <= p_.max_retries; ++attempt_) {
      std::optional<StepFailure> failure;
      if (run_phases(step, next, entry, failure)) return true;
      if (!failure) return false;
      FailureRecord rec;
      rec.ap_index = result_.log.size() - 1;
      rec.component = step.component;
      rec.cause = classify_failure(failure->ap, failure->result);
      rec.signal = failure->result.signal;
      rec.detail = failure->result.detail;
      rec.t = t_;
      const bool last_try = attempt_ == p_.max_retries;
      bool retry = false;
      if (last_try) {
        rec.recovery = "gave up after " + std::to_string(p_.max_retries) + " retries";
      } else {
        retry = recover(step, *failure, entry, rec.recovery);
      }
      result_.failures.push_back(rec);
      if (!let_go_before_moving(step, *failure)) return false;
      if (!retry) return false;
    }
    return false;
  }

  // Before the arm moves again after a failure: a bit that stalled in a screw head (or slipped in
  // it), or fingers on a cap that would not turn, still hold the part the thread holds, and would
  // drag the tool against the thread; fingers a part slipped out of (or that closed on nothing)
  // are closed, and would come down onto the part they are to grip again (the cap: 81 N on its
  // top, 24 mm above the grasp).
  bool let_go_before_moving(const PlanStep& step, const StepFailure& f) {
    using S = ApResult::Signal;
    const auto tool = world_.robot.mounted_tool;
    if (!tool) return true;
    const bool bit = a_.tools()[*tool].kind == model::ToolKind::kScrewdriver;
    const bool stuck = (f.result.signal == S::kTorqueLimit || f.result.signal == S::kCamOut) &&
                       holding(step.component) && step.mp == Mp::kTwist;
    const bool emptied = f.result.signal == S::kGraspLost && !bit && !world_.robot.held_object;
    if (!stuck && !emptied) return true;
    std::optional<StepFailure> ignored;
    const bool ok = exec(tool_only(bit ? "disengage" : "open", *tool, ToolCmd::kOpen,
                                   step.component, "recovery: let go of the part"),
                         Phase::kProcess, ignored);
    if (ok && !result_.failures.empty()) {
      result_.failures.back().recovery += bit ? "; bit disengaged" : "; gripper opened";
    }
    return ok;
  }

  // Chooses the re-entry point for a retry and prepares the state. Returns false when a retry
  // cannot help; `what` says what was done or why not.
  bool recover(const PlanStep& step, const StepFailure& f, Phase& entry, std::string& what) {
    using S = ApResult::Signal;
    const std::size_t c = step.component;
    ObjectState& o = world_.objects[c];
    switch (f.result.signal) {
      case S::kNoPath:
        what = "no path: a planning error, left to replanning";
        return false;
      case S::kTorqueLimit: {
        const auto tool = tool_index(step.tool);
        const double max = tool ? a_.tools()[*tool].max_torque : 0.0;
        if (torque_this_try(max) >= max - 1e-9) {
          what = fmt::format("gave up: already at the tool's torque limit {:.2f} N·m", max);
          return false;
        }
        torque_scale_ = std::min(torque_scale_ * p_.torque_boost, 1.0 / p_.screw_torque_fraction);
        entry = Phase::kMove;
        what = fmt::format("retry with torque limit {:.2f} N·m", torque_this_try(max));
        return true;
      }
      case S::kGraspLost:
        if (!holding(c) && o.status == ObjectStatus::kHeld) o.status = ObjectStatus::kLoose;
        o.source = PoseSource::kPerceived;
        entry = f.phase == Phase::kGetObj ? Phase::kGetObj : Phase::kMove;
        what = "re-perceive the component and re-grasp it";
        return true;
      case S::kToolChangerFault:
        entry = f.phase == Phase::kPutTool ? Phase::kPutTool : Phase::kTool;
        what = "retry the tool change";
        return true;
      case S::kFeaturesLost:
        if (f.ap.kind != ApKind::kFinePos || !f.result.X_WC_observed) break;
        // The servo cannot close; the executor re-localized its target: the retry positions on
        // that pose under position control and leaves the last millimetre to the compliant
        // contact skill.
        position_fallback_ = true;
        entry = Phase::kMove;
        what = "visual servoing lost: re-localized, fall back to position control";
        return true;
      default: break;
    }
    // Sense-and-control failures: the estimate was off. Re-localize and re-approach.
    if (!holding(c)) o.source = PoseSource::kPerceived;
    entry = f.phase == Phase::kPut ? Phase::kPut
            : f.phase == Phase::kGetObj ? Phase::kGetObj
            : f.phase == Phase::kTool || f.phase == Phase::kPutTool ? f.phase
                                                                    : Phase::kMove;
    what = "re-perceive and re-approach";
    return true;
  }

  bool run_phases(const PlanStep& step, const PlanStep* next, Phase entry,
                  std::optional<StepFailure>& failure) {
    const std::size_t c = step.component;
    const std::optional<std::size_t> tool = tool_index(step.tool);
    if (!tool) {
      result_.reason = fmt::format("no {} in the tool rack for '{}'", model::to_string(step.tool),
                                   a_.component(c).name);
      return false;
    }
    if (entry <= Phase::kTool) {
      // A different tool left on the flange (after a replan or a failure) goes back first.
      const auto mounted = world_.robot.mounted_tool;
      if (mounted && mounted != tool && !world_.robot.held_object &&
          !exec(tool_change(false, *mounted, "(10) tool_{i+1} != tool_i"), Phase::kTool, failure)) {
        return false;
      }
      if (rule_get_tool(tool, world_.robot.mounted_tool) &&
          !exec(tool_change(true, *tool, "(9) tool_i != tool_{i-1}"), Phase::kTool, failure)) {
        return false;
      }
    }
    if (entry <= Phase::kGetObj && rule_get_obj(sense_, holding(c)) &&
        (step.mp != Mp::kPut || sense_ == PlanSense::kAssembly)) {
      if (!get_obj(c, *tool, failure)) return false;
    }
    if (step.mp == Mp::kPut) {
      // An explicit put: (6) [putObj] [move]. In assembly its inverse is the fetch above.
      if (sense_ == PlanSense::kDisassembly && entry <= Phase::kPut && holding(c) &&
          !put(c, *tool, failure)) {
        return false;
      }
    } else {
      if (entry <= Phase::kMove && !approach(step, failure)) return false;
      if (entry <= Phase::kProcess && !process(step, *tool, failure)) return false;
      // (4) ... move put: only when the next primitive is on another component, rule (13).
      if (entry <= Phase::kPut &&
          rule_put_obj(next ? std::optional(next->component) : std::nullopt, c, holding(c)) &&
          !put(c, *tool, failure)) {
        return false;
      }
    }
    // After the last step, the tool the following work starts with counts as the next one.
    const std::optional<model::ToolKind> kind_next = next ? std::optional(next->tool) : then_tool_;
    const std::optional<std::size_t> tool_next =
        kind_next ? tool_index(*kind_next) : std::optional<std::size_t>();
    if (rule_put_tool(world_.robot.mounted_tool, tool_next, !kind_next) &&
        !world_.robot.held_object &&
        !exec(tool_change(false, *world_.robot.mounted_tool,
                          kind_next ? "(10) tool_{i+1} != tool_i" : "(10) MP_{i+1} = {}"),
              Phase::kPutTool, failure)) {
      return false;
    }
    return true;
  }

  // (14) getObj: take the component from its storage place.
  bool get_obj(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
    const Pose X_WG = world_.objects[c].X_WC * in_.grasp_frame(c);
    const Pose X_pre = translated(X_WG, Vector3(0, 0, p_.approach_distance));
    if (rule_rough_pos(X_pre, world_.robot.X_WT, p_.position_tolerance, p_.angle_tolerance) &&
        !exec(rough_pos(X_pre, c, "(11) p_g != p_robot"), Phase::kGetObj, failure)) {
      return false;
    }
    // The screwdriver's bit finds the head by force; the gripper's open fingers straddle the
    // part, so it moves to the grasp pose and closes there.
    const bool screwdriver = a_.tools()[tool].kind == model::ToolKind::kScrewdriver;
    SkillPrimitive ap =
        screwdriver ? contact(ApKind::kGetObj, "getObj", X_WG, p_.engage_force,
                              p_.approach_distance + 0.01, c, "(14) MP in assemblySequence")
                    : stroke("getObj", X_WG, c, "(14) MP in assemblySequence");
    ap.kind = ApKind::kGetObj;
    ap.tau = {tool, ToolCmd::kClose, 0.0, true, 0.0};
    return exec(ap, Phase::kGetObj, failure);
  }

  // (5) move → [roughPos] [finePos] to the pre-pose of the work.
  bool approach(const PlanStep& step, std::optional<StepFailure>& failure) {
    const std::size_t c = step.component;
    const Pose X_pre = pre_pose(step);
    const std::optional<std::size_t> target = in_.servo_target(c, sense_, world_);
    const bool fine =
        !position_fallback_ && target &&
        rule_fine_pos(world_.objects[*target].source, !a_.component(*target).markers_C.empty());
    const Pose& X_goal = X_pre;  // finePos servoes at the pre-pose itself
    if (rule_rough_pos(X_goal, world_.robot.X_WT, p_.position_tolerance, p_.angle_tolerance) &&
        !exec(rough_pos(X_goal, c, "(11) p_g != p_robot"), Phase::kMove, failure)) {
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
      if (pass > 0 && !exec(rough_pos(X_fine, c, "(11) p_g != p_robot"), Phase::kMove, failure)) {
        return false;
      }
      // eq. (8): TF = rgbd, all axes vsc, d = the desired image features, λ = f̂_g.
      SkillPrimitive ap = base(ApKind::kFinePos, "finePos", "(12) p_g != p_vp", c);
      ap.hm.frame = TaskFrame::kRgbd;
      ap.hm.control = all_axes(ControlMode::kVsc);
      ap.hm.X_WG = X_fine;
      ap.hm.vsc_component = target;
      ap.hm.features_des = in_.project_markers(
          *target, t.X_WC, X_fine * in_.camera_in_tcp(world_.robot.mounted_tool));
      ap.lambda.success = {{PredicateKind::kFeatureError, kZ, 0.0, p_.feature_tolerance, 0.0}};
      ap.lambda.timeout = p_.timeout_fine;
      if (!exec(ap, Phase::kMove, failure)) return false;
      if (!servo_again_) return true;
    }
    return true;
  }

  // The pre-pose of the work on the component's current belief. In assembly the component
  // comes down through any bore above its thread first.
  [[nodiscard]] Pose pre_pose(const PlanStep& step) const {
    const double extra =
        sense_ == PlanSense::kAssembly ? std::max(0.0, step.clear_travel - step.travel) : 0.0;
    return translated(work_start(step),
                      -step_direction_into(step) * (p_.approach_distance + extra));
  }

  // Unit world direction in which the TCP moves to do the work: into the part.
  [[nodiscard]] Vector3 step_direction_into(const PlanStep& step) const {
    // Disassembly: the tool comes in against the removal direction; assembly: along the joining
    // direction.
    return sense_ == PlanSense::kDisassembly ? Vector3(-step.direction_W)
                                             : Vector3(step.direction_W);
  }

  // TCP pose where the work starts: the grasp on the component (disassembly), or the grasp at
  // the entrance of the joint (assembly).
  [[nodiscard]] Pose work_start(const PlanStep& step) const {
    const std::size_t c = step.component;
    if (sense_ == PlanSense::kDisassembly) return work_grasp(c);
    const Pose X_WGt = in_.assembled_pose(c, world_) * in_.grasp_frame(c);
    return translated(X_WGt, -step.direction_W * step.travel);
  }

  bool process(const PlanStep& step, std::size_t tool, std::optional<StepFailure>& failure) {
    const std::size_t c = step.component;
    const bool screwdriver = a_.tools()[tool].kind == model::ToolKind::kScrewdriver;
    const Vector3 into = step_direction_into(step);
    const Pose X_start = work_start(step);
    const std::string rule = fmt::format("(4) processObj {}", planning::to_string(step.mp));
    const auto run = [&](SkillPrimitive ap) { return exec(std::move(ap), Phase::kProcess, failure); };
    const double torque = torque_this_try(a_.tools()[tool].max_torque);
    const double turns = step.pitch > 0.0 ? step.travel / step.pitch : 0.0;
    // How far the component must move along its axis to be clear of every bore.
    const double clear = std::max(step.travel, step.clear_travel);

    if (sense_ == PlanSense::kDisassembly) {
      const Vector3 out = step.direction_W;
      if (screwdriver) {
        // Approach along the screw axis, engage the bit under force control, turn out while
        // following the thread, retract holding the screw.
        if (!run(stroke("approach", translated(X_start, -into * p_.standoff), c, rule))) return false;
        if (!run(contact(ApKind::kProcess, "engage", X_start, p_.engage_force,
                         p_.standoff + p_.engage_travel, c, rule))) {
          return false;
        }
        SkillPrimitive turn = contact(ApKind::kProcess, "turn", translated(X_start, out * step.travel),
                                      p_.follow_force, 0.0, c, rule);
        // Half a turn beyond the thread's length makes sure it has run out.
        comply_across_axis(turn);  // the bit follows the screw's axis, as in a floating holder
        turn.tau = {tool, ToolCmd::kUnscrew, torque, false,
                    2.0 * std::numbers::pi * (turns + 0.5)};
        turn.lambda.success = {tool_done()};
        turn.lambda.failure = {tool_fault()};
        turn.lambda.timeout = 2.0 * turns * 2.0 * std::numbers::pi / p_.turn_rate + 5.0;
        if (!run(turn)) return false;
        return run(stroke("retract", translated(X_start, out * (clear + p_.lift_clearance)), c,
                          rule));
      }
      if (!run(stroke("approach", X_start, c, rule))) return false;
      // Close compliant across the tool axis: the fingers centre on the part the assembly holds
      // instead of pressing it against its bore.
      SkillPrimitive grasp = tool_only("grasp", tool, ToolCmd::kClose, c, rule);
      grasp.hm.frame = TaskFrame::kTool;
      grasp.hm.control = all_axes(ControlMode::kPos);
      comply_across_axis(grasp);
      if (!run(grasp)) return false;
      if (step.mp == Mp::kTwist && !turn_strokes(step, tool, ToolCmd::kTurnOut, c, rule, failure)) {
        return false;
      }
      SkillPrimitive lift = stroke(step.mp == Mp::kPull ? "pull" : "lift",
                                   translated(X_start, out * (clear + p_.lift_clearance)), c, rule,
                                   {force_above(kZ, p_.pull_guard_force)});
      if (step.mp == Mp::kPull) {
        // Out of a bore: compliant across the axis (zero force) so the part centres itself
        // instead of binding, position-controlled along it under the force guard.
        lift.hm.frame = TaskFrame::kTool;
        lift.hm.speed = p_.contact_speed;
        comply_across_axis(lift);
      }
      return run(lift);
    }

    // Assembly: the component is held at the pre-pose above its joint.
    const Pose X_target = translated(X_start, into * step.travel);
    if (!run(stroke("approach", translated(X_start, -into * p_.standoff), c, rule))) return false;
    if (screwdriver) {
      if (!run(contact(ApKind::kProcess, "engage", X_start, p_.engage_force, p_.standoff + p_.engage_travel, c,
                       rule))) {
        return false;
      }
      SkillPrimitive turn = contact(ApKind::kProcess, "turn", X_target, p_.follow_force, 0.0, c, rule);
      comply_across_axis(turn);
      turn.tau = {tool, ToolCmd::kScrew, torque, false, 0.0};
      turn.lambda.success = {tool_done()};
      turn.lambda.failure = {tool_fault()};
      turn.lambda.timeout = 2.0 * turns * 2.0 * std::numbers::pi / p_.turn_rate + 5.0;
      if (!run(turn)) return false;
    } else if (step.mp == Mp::kPull) {
      // Insertion: force along the axis, compliant across it (zero force) so the bore's lead-in
      // centres the part, as in the pull.
      SkillPrimitive insert = contact(ApKind::kProcess, "insert", X_target, p_.insert_force, 0.0, c, rule);
      comply_across_axis(insert);
      insert.lambda.success = {force_above(kZ, 0.8 * p_.insert_force),
                               travelled(p_.standoff + step.travel - 0.001)};
      insert.lambda.all_of = true;
      insert.lambda.failure = {};
      insert.lambda.timeout = p_.timeout_contact + 10.0 * step.travel / 0.01;
      if (!run(insert)) return false;
    } else {
      if (!run(contact(ApKind::kProcess, "place", X_start, p_.place_force, p_.standoff + 0.01, c,
                       rule))) {
        return false;
      }
      if (step.mp == Mp::kTwist && !turn_strokes(step, tool, ToolCmd::kTurnIn, c, rule, failure)) {
        return false;
      }
    }
    if (!run(tool_only("release", tool, ToolCmd::kOpen, c, rule))) return false;
    return run(stroke("retract", translated(X_target, -into * p_.approach_distance), c, rule));
  }

  // {processObj}: gripper turning strokes, repeated until the thread lets go (or is seated).
  bool turn_strokes(const PlanStep& step, std::size_t tool, ToolCmd cmd, std::size_t c,
                    const std::string& rule, std::optional<StepFailure>& failure) {
    const double sign = cmd == ToolCmd::kTurnOut ? 1.0 : -1.0;
    const double total_angle =
        step.pitch > 0.0 ? 2.0 * std::numbers::pi * step.travel / step.pitch : 0.0;
    double turned = 0.0;  // as measured: a robot may stop a stroke where its wrist ends
    for (int stroke_index = 0; stroke_index < p_.max_strokes; ++stroke_index) {
      const double remaining = std::max(0.0, total_angle - turned);
      const double angle = std::min(p_.turn_stroke, remaining);
      const Vector3 out = sense_ == PlanSense::kDisassembly ? Vector3(step.direction_W)
                                                            : Vector3(-step.direction_W);
      const double rise = sign * angle / (2.0 * std::numbers::pi) * step.pitch;
      // A right-hand thread comes out turning positively about its out direction; the wrist
      // turns about its own z, which points into the part when it grips from outside.
      const double wrist_angle =
          world_.robot.X_WT.linear().col(2).dot(out) >= 0.0 ? sign * angle : -sign * angle;
      SkillPrimitive turn = base(ApKind::kProcess, "turn", rule, c);
      turn.hm.frame = TaskFrame::kTool;
      turn.hm.control = force_along_z();
      follow_thread(turn);  // the part turns about its own axis, not the TCP's
      turn.hm.F_des[kZ] = p_.follow_force;
      turn.hm.X_WG = rotated_about_own_z(translated(world_.robot.X_WT, out * rise), wrist_angle);
      turn.tau = {tool, cmd, sign * p_.turn_stroke, false, 0.0};
      turn.lambda.success = {tool_done()};
      // Turning in, the part is seated where the turn meets its seat: the torque about the axis
      // rises past the thread's running friction (the turned angle alone overshoots when the
      // thread caught lower than its start).
      if (cmd == ToolCmd::kTurnIn) turn.lambda.success.push_back(force_above(kRz, p_.seat_torque));
      turn.lambda.failure = {tool_fault()};
      // Turning out, the wrist is held to the tool's torque as a screwdriver's clutch is: a
      // thread that holds beyond it (seized) stops the stroke as a torque limit.
      const double max_torque = a_.tools()[tool].max_torque;
      if (cmd == ToolCmd::kTurnOut && max_torque > 0.0) {
        turn.lambda.failure.push_back(force_above(kRz, torque_this_try(max_torque)));
      }
      turn.lambda.timeout = p_.timeout_contact;
      const Pose X_before = world_.robot.X_WT;
      if (!exec(turn, Phase::kProcess, failure)) return false;
      if (result_.log.back().result.process_done) return true;
      turned += rotation_angle(X_before, world_.robot.X_WT);
      // Regrip: open, turn the wrist back, close again.
      if (!exec(tool_only("open", tool, ToolCmd::kOpen, c, rule), Phase::kProcess, failure)) {
        return false;
      }
      // A full stroke back (the robot stops where its wrist ends), so the next one is full too.
      const double back_angle = wrist_angle < 0.0 ? p_.turn_stroke : -p_.turn_stroke;
      SkillPrimitive back =
          stroke("rotate_back", rotated_about_own_z(world_.robot.X_WT, back_angle), c, rule);
      back.hm.frame = TaskFrame::kTool;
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

  // (6) put → [putObj] [move]: carry to the storage, place with contact detection, release,
  // and the release move.
  bool put(std::size_t c, std::size_t tool, std::optional<StepFailure>& failure) {
    const Component& comp = a_.component(c);
    const Pose X_WG = *comp.X_WS * in_.grasp_frame(c);
    const Pose X_pre = translated(X_WG, Vector3(0, 0, p_.approach_distance));
    if (rule_rough_pos(X_pre, world_.robot.X_WT, p_.position_tolerance, p_.angle_tolerance) &&
        !exec(rough_pos(X_pre, c, "(11) p_g != p_robot"), Phase::kPut, failure)) {
      return false;
    }
    SkillPrimitive ap = contact(ApKind::kPutObj, "putObj", X_WG, p_.place_force,
                                p_.approach_distance + 0.01, c, "(13) C_{i+1} != C_i");
    ap.tau = {tool, ToolCmd::kOpen, 0.0, true, 0.0};
    if (!exec(ap, Phase::kPut, failure)) return false;
    SkillPrimitive release = rough_pos(X_pre, c, "(11) p_g != p_robot");
    release.kind = ApKind::kRelease;
    release.name = "release";
    return exec(release, Phase::kPut, failure);
  }

  using Component = model::Component;

  const Interpreter& in_;
  const model::Assembly& a_;
  const SkillParameters& p_;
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

}  // namespace

Interpreter::Interpreter(const model::Assembly& assembly, SkillParameters parameters)
    : assembly_(assembly), parameters_(std::move(parameters)) {}

RunResult Interpreter::run(const planning::Plan& plan, Executor& executor, WorldState& world,
                           const Replanner& replanner, double t0, const ApObserver& observer,
                           std::optional<model::ToolKind> then_tool) const {
  if (world.objects.size() != assembly_.components().size()) {
    throw ScenarioError(fmt::format("world state has {} objects, the assembly {} components",
                                    world.objects.size(), assembly_.components().size()));
  }
  Session session(*this, assembly_, executor, world, t0, observer, then_tool);
  return session.run(plan, replanner);
}

Pose Interpreter::grasp_frame(std::size_t component) const {
  const model::Component& c = assembly_.component(component);
  if (!c.grasps.empty()) return c.grasps.front().X_CG;
  const double top = c.shape.type == model::ShapeType::kBox ? 0.5 * c.shape.box_size.z()
                                                            : 0.5 * c.shape.length;
  return pose_from_xyz_rpy(Vector3(0, 0, top), Vector3(std::numbers::pi, 0, 0));
}

Pose Interpreter::assembled_pose(std::size_t component, const WorldState& world) const {
  // The partner that locates the component: a threaded or concentric one first, else a plane.
  std::optional<std::size_t> partner;
  for (int pass = 0; pass < 2 && !partner; ++pass) {
    for (std::size_t k : assembly_.contacts_of(component)) {
      const model::Contact& contact = assembly_.contact(k);
      const bool axial = contact.type == model::ContactType::kScrewed ||
                         contact.type == model::ContactType::kConcentric;
      if ((pass == 0) != axial) continue;
      const std::size_t other = contact.other(component);
      // The partner must be one that stays: a base, or a part placed before this one.
      if (assembly_.component(other).is_base() ||
          world.objects[other].status == ObjectStatus::kInPlace) {
        partner = other;
        break;
      }
    }
  }
  if (!partner) return assembly_.X_WC(component);
  const Pose X_PC = assembly_.X_WC(*partner).inverse() * assembly_.X_WC(component);
  return world.objects[*partner].X_WC * X_PC;
}

std::optional<std::size_t> Interpreter::servo_target(std::size_t component,
                                                     planning::PlanSense sense,
                                                     const WorldState& world) const {
  const auto span = [&](std::size_t c) {
    const std::vector<Vector3>& m = assembly_.component(c).markers_C;
    double widest = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      for (std::size_t j = i + 1; j < m.size(); ++j) widest = std::max(widest, (m[i] - m[j]).norm());
    }
    return widest;
  };
  std::optional<std::size_t> best;
  double best_span = 0.0;
  const auto consider = [&](std::size_t c) {
    const double widest = span(c);
    if (widest > best_span) {
      best_span = widest;
      best = c;
    }
  };
  // A component in the gripper hides its own markers and moves with the camera: never servo on
  // it.
  if (sense == planning::PlanSense::kDisassembly &&
      world.objects[component].status != ObjectStatus::kHeld) {
    consider(component);
  }
  for (std::size_t k : assembly_.contacts_of(component)) {
    const std::size_t other = assembly_.contact(k).other(component);
    if (assembly_.component(other).is_base() ||
        world.objects[other].status == ObjectStatus::kInPlace) {
      consider(other);
    }
  }
  return best;
}

const Pose& Interpreter::camera_in_tcp(std::optional<std::size_t> tool) const {
  if (tool && *tool < parameters_.X_TCam_per_tool.size()) {
    return parameters_.X_TCam_per_tool[*tool];
  }
  return parameters_.X_TCam;
}

std::vector<Eigen::Vector2d> Interpreter::project_markers(std::size_t component, const Pose& X_WC,
                                                          const Pose& X_WCam) const {
  const CameraIntrinsics& cam = assembly_.camera().intrinsics;
  std::vector<Eigen::Vector2d> out;
  const Pose X_CamC = X_WCam.inverse() * X_WC;
  for (const Vector3& m : assembly_.component(component).markers_C) {
    const Vector3 p = X_CamC * m;
    out.push_back(project(cam, Vector3(p.x(), p.y(), std::max(p.z(), 1e-6))));
  }
  return out;
}

}  // namespace maintbot::skills
