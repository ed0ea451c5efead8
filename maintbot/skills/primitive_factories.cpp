// Session: the skill primitives AP = ⟨HM, τ, λ⟩ (eq. 2) the general sequences are built from.
#include <string>
#include <utility>

#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills::internal {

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

void along_work(SkillPrimitive& ap, const Pose& X_WG_nominal, const Vector3& into_W) {
  const Vector3 into_G = X_WG_nominal.linear().transpose() * into_W.normalized();
  if (into_G.z() > 1.0 - 1e-9) {
    ap.hm.R_FK = Rotation::Identity();
    return;
  }
  ap.hm.R_FK = Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), into_G).toRotationMatrix();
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

Predicate travelled(double distance) { return {PredicateKind::kTravelled, kZ, 0.0, distance, 0.0}; }

Predicate tool_done() { return {PredicateKind::kToolDone, kZ, 0.0, 0.0, 0.0}; }
Predicate tool_fault() { return {PredicateKind::kToolFault, kZ, 0.0, 0.0, 0.0}; }

SkillPrimitive Session::base(ApKind kind, std::string name, std::string_view rule,
                             std::optional<std::size_t> component) const {
  SkillPrimitive ap;
  ap.kind = kind;
  ap.name = std::move(name);
  ap.rule = std::string(rule);
  ap.component = component;
  ap.mp_index = mp_index_;
  return ap;
}

SkillPrimitive Session::rough_pos(const Pose& X_WG, std::optional<std::size_t> c) const {
  // eq. (7): TF = world, all axes pos, d = the goal pose, λ = p_g reached.
  SkillPrimitive ap = base(ApKind::kRoughPos, "roughPos", kRoughPosRule.label, c);
  ap.hm.frame = TaskFrame::kWorld;
  ap.hm.control = all_axes(ControlMode::kPos);
  ap.hm.X_WG = X_WG;
  ap.lambda.success = {pose_reached(params_)};
  ap.lambda.timeout = params_.timeout_rough;
  return ap;
}

SkillPrimitive Session::tool_change(bool get, std::size_t tool, std::string_view rule) const {
  SkillPrimitive ap = base(get ? ApKind::kGetTool : ApKind::kPutTool, get ? "getTool" : "putTool",
                           rule, std::nullopt);
  ap.hm.frame = TaskFrame::kWorld;
  ap.hm.control = all_axes(ControlMode::kPos);
  ap.hm.X_WG = assembly_.tools()[tool].X_WR;
  ap.tau = {tool, get ? ToolCmd::kAttach : ToolCmd::kDetach, 0.0, true, 0.0};
  ap.lambda.success = {tool_done()};
  ap.lambda.failure = {tool_fault()};
  ap.lambda.timeout = params_.timeout_rough + params_.timeout_tool;
  return ap;
}

// A straight stroke of the TCP to X_WG in the tool frame, all axes position-controlled.
SkillPrimitive Session::stroke(std::string name, const Pose& X_WG, std::size_t c,
                               std::string_view rule, std::vector<Predicate> failure) const {
  SkillPrimitive ap = base(ApKind::kProcess, std::move(name), rule, c);
  ap.hm.frame = TaskFrame::kTcp;
  ap.hm.control = all_axes(ControlMode::kPos);
  ap.hm.X_WG = X_WG;
  ap.lambda.success = {pose_reached(params_)};
  ap.lambda.failure = std::move(failure);
  ap.lambda.timeout = params_.timeout_contact;
  return ap;
}

// Force-controlled motion along the tool axis until contact: z ftc at `force`, x y and the
// rotations held in position.
SkillPrimitive Session::contact(ApKind kind, std::string name, const Pose& X_WG_expected,
                                double force, double max_travel, std::size_t c,
                                std::string_view rule) const {
  SkillPrimitive ap = base(kind, std::move(name), rule, c);
  ap.hm.frame = TaskFrame::kTool;
  ap.hm.control = force_along_z();
  ap.hm.X_WG = X_WG_expected;
  ap.hm.F_des[kZ] = force;
  ap.lambda.success = {force_above(kZ, 0.8 * force)};
  ap.lambda.failure = {travelled(max_travel)};
  ap.lambda.timeout = params_.timeout_contact;
  return ap;
}

SkillPrimitive Session::tool_only(std::string name, std::size_t tool, ToolCmd cmd, std::size_t c,
                                  std::string_view rule, double value) const {
  SkillPrimitive ap = base(ApKind::kProcess, std::move(name), rule, c);
  ap.hm.frame = TaskFrame::kTcp;
  ap.hm.X_WG = world_.robot.X_WT;
  ap.tau = {tool, cmd, value, false, 0.0};
  ap.lambda.success = {tool_done()};
  ap.lambda.failure = {tool_fault()};
  ap.lambda.timeout = params_.timeout_tool;
  return ap;
}

}  // namespace maintbot::skills::internal
