#include "maintbot/skills/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "maintbot/core/enum_names.hpp"

namespace maintbot::skills {

bool GetToolRule::operator()(std::optional<std::size_t> tool_i,
                             std::optional<std::size_t> mounted) const {
  return tool_i.has_value() && (!mounted.has_value() || *mounted != *tool_i);
}

bool PutToolRule::operator()(std::optional<std::size_t> tool_i,
                             std::optional<std::size_t> tool_next, bool is_last_step) const {
  if (!tool_i) return false;  // nothing mounted, nothing to put away
  return is_last_step || tool_next != tool_i;
}

bool RoughPosRule::operator()(const Pose& X_WG, const Pose& X_WT, double position_tolerance,
                              double angle_tolerance) const {
  return translation_distance(X_WG, X_WT) > position_tolerance ||
         rotation_angle(X_WG, X_WT) > angle_tolerance;
}

bool FinePosRule::operator()(PoseSource goal_source, bool target_has_features) const {
  const bool uncertain = goal_source == PoseSource::kPrior || goal_source == PoseSource::kPerceived;
  return uncertain && target_has_features;
}

bool PutObjRule::operator()(std::optional<std::size_t> component_next, std::size_t component_i,
                            bool holding_component_i) const {
  return holding_component_i && component_next != component_i;
}

bool GetObjRule::operator()(planning::PlanSense sense, bool holding_component_i) const {
  return sense == planning::PlanSense::kAssembly && !holding_component_i;
}

const Rule* rule_of_label(std::string_view label) {
  if (label == kPutToolRule.label_last) return &kPutToolRule;
  const auto it =
      std::find_if(kRules.begin(), kRules.end(), [&](const Rule* r) { return r->label == label; });
  return it == kRules.end() ? nullptr : *it;
}

std::string_view to_string(ApPhase phase) {
  static constexpr std::array<std::string_view, 6> kNames{"tool",    "get_obj", "move",
                                                          "process", "put",     "put_tool"};
  return name_of(phase, kNames);
}

std::string ApKinds::describe() const {
  std::string out;
  // kProcess is ApKind's last value.
  for (unsigned k = 0; k <= static_cast<unsigned>(ApKind::kProcess); ++k) {
    const auto kind = static_cast<ApKind>(k);
    if (contains(kind)) out += fmt::format("{}{}", out.empty() ? "" : " ", to_string(kind));
  }
  return out;
}

std::string notation(const Slot& slot) {
  switch (slot.multiplicity) {
    case Multiplicity::kOnce:
      return std::string(slot.name);
    case Multiplicity::kAtMostOnce:
      return fmt::format("[{}]", slot.name);
    case Multiplicity::kAtLeastOnce:
      return fmt::format("{{{}}}", slot.name);
  }
  return std::string(slot.name);
}

const Slot& slot_of(SlotId id) {
  for (const Sequence* sequence : kSequences) {
    for (const Slot& slot : sequence->slots) {
      if (slot.id == id) return slot;
    }
  }
  throw std::logic_error("a slot missing from the sequence tables");
}

std::string process_label(planning::Mp mp) {
  return fmt::format("({}) {} {}", kSequence4.equation, slot_of(SlotId::kProcessObj).name,
                     planning::to_string(mp));
}

}  // namespace maintbot::skills
