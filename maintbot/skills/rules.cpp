#include "maintbot/skills/rules.hpp"

namespace maintbot::skills {

bool rule_get_tool(std::optional<std::size_t> tool_i, std::optional<std::size_t> mounted) {
  return tool_i.has_value() && (!mounted.has_value() || *mounted != *tool_i);
}

bool rule_put_tool(std::optional<std::size_t> tool_i, std::optional<std::size_t> tool_next,
                   bool is_last_step) {
  if (!tool_i) return false;  // nothing mounted, nothing to put away
  return is_last_step || tool_next != tool_i;
}

bool rule_rough_pos(const Pose& X_WG, const Pose& X_WT, double position_tolerance,
                    double angle_tolerance) {
  return translation_distance(X_WG, X_WT) > position_tolerance ||
         rotation_angle(X_WG, X_WT) > angle_tolerance;
}

bool rule_fine_pos(PoseSource goal_source, bool target_has_features) {
  const bool uncertain = goal_source == PoseSource::kPrior || goal_source == PoseSource::kPerceived;
  return uncertain && target_has_features;
}

bool rule_put_obj(std::optional<std::size_t> component_next, std::size_t component_i,
                  bool holding_component_i) {
  return holding_component_i && component_next != component_i;
}

bool rule_get_obj(planning::PlanSense sense, bool holding_component_i) {
  return sense == planning::PlanSense::kAssembly && !holding_component_i;
}

}  // namespace maintbot::skills
