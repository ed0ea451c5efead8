// Session: retries and their re-entry points, letting go before moving, leaving a part out.
#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills::internal {
namespace {

// Not a rule of the paper: what recovery inserts before the arm moves again.
constexpr std::string_view kLetGoLabel = "recovery: let go of the part";

}  // namespace

bool Session::execute_step(PlanSense sense, const PlanStep& step, const PlanStep* next,
                           std::size_t index) {
  sense_ = sense;
  mp_index_ = index;
  Phase entry = Phase::kTool;
  torque_scale_ = 1.0;
  position_fallback_ = false;
  for (attempt_ = 0; attempt_ <= params_.max_retries; ++attempt_) {
    std::optional<StepFailure> failure;
    if (run_phases(step, next, entry, failure)) return true;
    if (!failure) return false;
    FailureRecord rec;
    rec.ap_index = result_.log.size() - 1;
    rec.component = step.component;
    rec.cause = classify_failure(failure->ap, failure->result);
    rec.signal = failure->result.signal;
    rec.detail = failure->result.detail;
    rec.t = t_ - failure->result.look_s;  // when the signal came, before any look after it
    const bool last_try = attempt_ == params_.max_retries;
    bool retry = false;
    if (last_try) {
      rec.recovery = "gave up after " + std::to_string(params_.max_retries) + " retries";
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
bool Session::let_go_before_moving(const PlanStep& step, const StepFailure& f) {
  using S = ApResult::Signal;
  const auto tool = world_.robot.mounted_tool;
  if (!tool) return true;
  const bool bit = assembly_.tools()[*tool].kind == model::ToolKind::kScrewdriver;
  const bool stuck = (f.result.signal == S::kTorqueLimit || f.result.signal == S::kCamOut) &&
                     holding(step.component) && step.mp == Mp::kTwist;
  const bool emptied = f.result.signal == S::kGraspLost && !bit && !world_.robot.held_object;
  if (!stuck && !emptied) return true;
  std::optional<StepFailure> ignored;
  const bool ok = exec(
      tool_only(bit ? "disengage" : "open", *tool, ToolCmd::kOpen, step.component, kLetGoLabel),
      Phase::kProcess, ignored);
  if (ok && !result_.failures.empty()) {
    result_.failures.back().recovery += bit ? "; bit disengaged" : "; gripper opened";
  }
  return ok;
}

// Chooses the re-entry point for a retry and prepares the state. Returns false when a retry
// cannot help; `what` says what was done or why not.
bool Session::recover(const PlanStep& step, const StepFailure& f, Phase& entry, std::string& what) {
  using S = ApResult::Signal;
  const std::size_t c = step.component;
  ObjectState& o = world_.objects[c];
  switch (f.result.signal) {
    case S::kNoPath:
      what = "no path: a planning error, left to replanning";
      return false;
    case S::kTorqueLimit: {
      const auto tool = tool_index(step.tool);
      const double max = tool ? assembly_.tools()[*tool].max_torque : 0.0;
      if (torque_this_try(max) >= max - 1e-9) {
        what = fmt::format("gave up: already at the tool's torque limit {:.2f} N·m", max);
        return false;
      }
      torque_scale_ =
          std::min(torque_scale_ * params_.torque_boost, 1.0 / params_.screw_torque_fraction);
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
    default:
      break;
  }
  // Sense-and-control failures: the estimate was off. Re-localize and re-approach.
  if (!holding(c)) o.source = PoseSource::kPerceived;
  entry = f.phase == Phase::kPut                                  ? Phase::kPut
          : f.phase == Phase::kGetObj                             ? Phase::kGetObj
          : f.phase == Phase::kTool || f.phase == Phase::kPutTool ? f.phase
                                                                  : Phase::kMove;
  what = "re-perceive and re-approach";
  return true;
}

// Assembly gave up on `c`: a part still held goes back to its storage place. False when the
// robot cannot let go of it there.
bool Session::leave_out(std::size_t c) {
  if (!holding(c)) return true;
  const std::optional<std::size_t> tool = world_.robot.mounted_tool;
  std::optional<StepFailure> failure;
  if (tool && put(c, *tool, failure)) {
    if (!result_.failures.empty()) result_.failures.back().recovery += "; put back in storage";
    return true;
  }
  result_.reason = fmt::format("'{}' could not be assembled nor put back in storage",
                               assembly_.component(c).name);
  return false;
}

// Whether `c` touches a component that stays out (it would be assembled onto nothing).
bool Session::rests_on(std::size_t c, const std::vector<std::size_t>& out) const {
  for (const std::size_t k : assembly_.contacts_of(c)) {
    const std::size_t other = assembly_.contact(k).other(c);
    if (std::find(out.begin(), out.end(), other) != out.end()) return true;
  }
  return false;
}

FailureRecord Session::left_out_record(std::size_t c, std::size_t because) const {
  FailureRecord rec;
  rec.ap_index = result_.log.empty() ? 0 : result_.log.size() - 1;
  rec.component = c;
  rec.cause = FailureCause::kPlanning;
  rec.signal = ApResult::Signal::kGoalNotReached;
  rec.detail = fmt::format("goes onto '{}', which stays out", assembly_.component(because).name);
  rec.recovery = "left out";
  rec.t = t_;
  return rec;
}

}  // namespace maintbot::skills::internal
