#include "maintbot/planning/plan.hpp"

#include "maintbot/core/enum_names.hpp"

namespace maintbot::planning {

std::string_view to_string(Mp mp) {
  static constexpr std::array<std::string_view, 4> kNames{"move", "twist", "put", "pull"};
  return name_of(mp, kNames);
}

std::string_view to_string(Sdof sdof) {
  static constexpr std::array<std::string_view, 6> kNames{"fix",  "lin",  "rot",
                                                          "fits", "agpp", "free"};
  return name_of(sdof, kNames);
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

std::size_t tool_fetches(std::initializer_list<const Plan*> plans,
                         std::optional<model::ToolKind> start_tool) {
  std::size_t fetches = 0;
  for (const Plan* plan : plans) {
    for (const PlanStep& step : plan->steps) {
      if (start_tool != step.tool) ++fetches;
      start_tool = step.tool;
    }
  }
  return fetches;
}

}  // namespace maintbot::planning
