// Session: running one AP and the belief update from the executor's readings (section V-D).
#include <cmath>
#include <utility>

#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills::internal {

// Runs one AP, logs it and updates the world state. Returns false (and fills `failure`) when
// the AP did not succeed.
bool Session::exec(SkillPrimitive ap, Phase phase, std::optional<StepFailure>& failure) {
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
void Session::apply(const SkillPrimitive& ap, const ApResult& r) {
  RobotState& robot = world_.robot;
  // A pose the executor looked for, with what the run has learnt of the looks' registration.
  const std::optional<Pose> observed =
      r.X_WC_observed ? std::optional<Pose>(world_.X_look_correction * *r.X_WC_observed)
                      : std::nullopt;
  const std::optional<std::size_t> held_before = robot.held_object;
  robot.X_WT = r.X_WT;
  robot.mounted_tool = r.mounted_tool;
  robot.held_object = r.held_object;
  if (r.held_object && r.held_object != held_before) {  // grasped
    ObjectState& o = world_.objects[*r.held_object];
    if (observed) o.X_WC = *observed;
    robot.X_TO = robot.X_WT.inverse() * o.X_WC;
    if (robot.mounted_tool &&
        assembly_.tools()[*robot.mounted_tool].kind == model::ToolKind::kScrewdriver) {
      // A screw on the bit sits in its recess, on the bit's axis, wherever it was believed
      // (a belief 2 mm off was stored 2 mm off and the bit missed it there).
      robot.X_TO.translation().x() = 0.0;
      robot.X_TO.translation().y() = 0.0;
    }
    o.status = ObjectStatus::kHeld;
  }
  if (held_before && held_before != r.held_object) {  // released
    ObjectState& o = world_.objects[*held_before];
    o.X_WC =
        observed && ap.component == held_before ? *observed : robot.X_WT * robot.X_TO;
    const bool intended = ap.tau.cmd == ToolCmd::kOpen && ap.component == held_before;
    o.status = !intended                    ? ObjectStatus::kLoose
               : ap.kind == ApKind::kPutObj ? ObjectStatus::kStored
                                            : ObjectStatus::kInPlace;
    o.source = o.status == ObjectStatus::kStored ? PoseSource::kPredefined : PoseSource::kPerceived;
    if (o.status == ObjectStatus::kStored && assembly_.component(*held_before).X_WS) {
      o.X_WC = rest_on_support(o.X_WC, *assembly_.component(*held_before).X_WS);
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
  } else if (ap.kind == ApKind::kFinePos && ap.hm.vsc_component && observed) {
    // The servo lost its markers and the executor re-localized the component they belong to
    // (issue 9: the fall-back to position control goes on this pose); the component worked
    // on, in place on it, moves with it.
    relocalized(*ap.hm.vsc_component, *observed, true, PoseSource::kPerceived);
    move_with_servo_target(ap, PoseSource::kPerceived);
  } else if (observed && ap.component && !robot.held_object && !held_before) {
    // Looked for after a grasp closed on nothing: the part may have been pushed.
    relocalized(*ap.component, *observed, false, PoseSource::kPerceived);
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
bool Session::relocalized(std::size_t component, const Pose& X_WC_observed, bool untouched,
                          PoseSource source) {
  ObjectState& o = world_.objects[component];
  const bool from_survey =
      untouched && o.source == PoseSource::kPerceived && o.status == ObjectStatus::kInPlace;
  const bool gross = translation_distance(o.X_WC, X_WC_observed) > params_.survey_correction;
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
  // A servo (image-based) that found the survey off finds the looks, which register through the
  // same depth frames, as far off; a look that found it off says the survey was, not the looks.
  if (source == PoseSource::kVerified) {
    world_.X_look_correction = correction * world_.X_look_correction;
  }
  for (std::size_t j = 0; j < world_.objects.size(); ++j) {
    ObjectState& other = world_.objects[j];
    if (other.status != ObjectStatus::kInPlace || other.source != PoseSource::kPerceived) {
      continue;
    }
    // Looked at again where the correction says it stands; without a fresh look, corrected.
    const Pose X_guess = correction * other.X_WC;
    other.X_WC = X_guess;
    std::optional<Pose> seen = executor_.look_again(j, world_);
    if (seen) seen = world_.X_look_correction * *seen;
    if (seen && translation_distance(*seen, X_guess) < params_.survey_correction)
      other.X_WC = *seen;
  }
  return true;
}

// The finePos servoed on a partner of its component, whose pose was just updated: the
// component, if still in place, sits where the CAD puts it on that partner.
void Session::move_with_servo_target(const SkillPrimitive& ap, PoseSource source) {
  const std::size_t target = *ap.hm.vsc_component;
  if (!ap.component || *ap.component == target ||
      world_.objects[*ap.component].status != ObjectStatus::kInPlace) {
    return;
  }
  const Pose X_TC = assembly_.X_WC(target).inverse() * assembly_.X_WC(*ap.component);
  world_.objects[*ap.component].X_WC = world_.objects[target].X_WC * X_TC;
  world_.objects[*ap.component].source = source;
}

}  // namespace maintbot::skills::internal
