#include "maintbot/skills/interpreter.hpp"

#include <fmt/format.h>

#include <utility>

#include "maintbot/core/enum_names.hpp"
#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills {

std::string_view to_string(ApOutcome outcome) {
  static constexpr std::array<std::string_view, 3> kNames{"success", "failed", "timeout"};
  return name_of(outcome, kNames);
}

std::string_view to_string(FailureCause cause) {
  static constexpr std::array<std::string_view, 4> kNames{"none", "planning", "sense_and_control",
                                                          "device"};
  return name_of(cause, kNames);
}

std::string_view to_string(ApResult::Signal signal) {
  using S = ApResult::Signal;
  switch (signal) {
    case S::kNone:
      return "none";
    case S::kGoalNotReached:
      return "goal_not_reached";
    case S::kFeaturesLost:
      return "features_lost";
    case S::kForceLimit:
      return "force_limit";
    case S::kContactNotFound:
      return "contact_not_found";
    case S::kTorqueLimit:
      return "torque_limit";
    case S::kCamOut:
      return "cam_out";
    case S::kGraspLost:
      return "grasp_lost";
    case S::kToolChangerFault:
      return "tool_changer_fault";
    case S::kNoPath:
      return "no_path";
  }
  return "?";
}

FailureCause classify_failure(const SkillPrimitive& ap, const ApResult& result) {
  using S = ApResult::Signal;
  if (result.outcome == ApOutcome::kSuccess) return FailureCause::kNone;
  switch (result.signal) {
    case S::kNoPath:
      return FailureCause::kPlanning;
    case S::kGoalNotReached:
    case S::kFeaturesLost:
    case S::kForceLimit:
    case S::kContactNotFound:
      return FailureCause::kSenseAndControl;
    case S::kTorqueLimit:
    case S::kCamOut:
    case S::kGraspLost:
    case S::kToolChangerFault:
      return FailureCause::kDevice;
    case S::kNone:
      break;
  }
  // A time-out without a signal: the tool did not finish (device) or the motion did not converge.
  const bool tool_ap = ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool ||
                       (!moves(ap.hm.control) && ap.tau.cmd != ToolCmd::kNone);
  return tool_ap ? FailureCause::kDevice : FailureCause::kSenseAndControl;
}

Interpreter::Interpreter(const model::Assembly& assembly, SkillParameters parameters)
    : assembly_(assembly), parameters_(std::move(parameters)) {}

RunResult Interpreter::run(const planning::Plan& plan, Executor& executor, WorldState& world,
                           const Replanner& replanner, double t0, const ApObserver& observer,
                           std::optional<model::ToolKind> then_tool) const {
  if (world.objects.size() != assembly_.components().size()) {
    throw ScenarioError(fmt::format("world state has {} objects, the assembly {} components",
                                    world.objects.size(), assembly_.components().size()));
  }
  internal::Session session(*this, assembly_, executor, world, t0, observer, then_tool);
  return session.run(plan, replanner);
}

}  // namespace maintbot::skills
