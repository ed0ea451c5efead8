#include "maintbot/planning/plan.hpp"

namespace maintbot::planning {

std::string_view to_string(Mp mp) {
  switch (mp) {
    case Mp::kMove:
      return "move";
    case Mp::kTwist:
      return "twist";
    case Mp::kPut:
      return "put";
    case Mp::kPull:
      return "pull";
  }
  return "?";
}

std::string_view to_string(Sdof sdof) {
  switch (sdof) {
    case Sdof::kFix:
      return "fix";
    case Sdof::kLin:
      return "lin";
    case Sdof::kRot:
      return "rot";
    case Sdof::kFits:
      return "fits";
    case Sdof::kAgpp:
      return "agpp";
    case Sdof::kFree:
      return "free";
  }
  return "?";
}

std::string_view to_string(PlanSense sense) {
  return sense == PlanSense::kDisassembly ? "disassembly" : "assembly";
}

PlanStep inverted(const PlanStep& step) {
  PlanStep out = step;
  out.direction_W = -step.direction_W;
  return out;
}

Plan inverse(const Plan& plan) {
  Plan out;
  out.sense =
      plan.sense == PlanSense::kDisassembly ? PlanSense::kAssembly : PlanSense::kDisassembly;
  out.steps.reserve(plan.steps.size());
  for (auto it = plan.steps.rbegin(); it != plan.steps.rend(); ++it)
    out.steps.push_back(inverted(*it));
  return out;
}

}  // namespace maintbot::planning
