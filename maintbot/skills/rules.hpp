// The decision rules (9)–(14) of the paper's section V-C. Each is a pure boolean function of the
// live state; the interpreter evaluates them when it reaches the slot of the general sequences
// (4)–(6) they guard, so the program follows the state at run time, not the state at planning.
#pragma once

#include <cstddef>
#include <optional>

#include "maintbot/core/pose.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::skills {

// (9) getTool ← (tool_i ≠ tool_{i−1}) ∨ (tool_{i−1} = ∅): the step needs a tool and the flange
// carries another one or none. (The paper writes tool_i = ∅ for "no tool yet"; with the live
// state that is the mounted tool.)
[[nodiscard]] bool rule_get_tool(std::optional<std::size_t> tool_i,
                                 std::optional<std::size_t> mounted);

// (10) putTool ← (tool_{i+1} ≠ tool_i) ∨ (MP_{i+1} = ∅): the next step needs another tool, or
// there is no next step.
[[nodiscard]] bool rule_put_tool(std::optional<std::size_t> tool_i,
                                 std::optional<std::size_t> tool_next, bool is_last_step);

// (11) roughPos ← p_g,i ≠ p_robot: the robot is not yet at the goal (the paper prints the rule
// with '=' and reads it as "the goal is given and must be reached").
[[nodiscard]] bool rule_rough_pos(const Pose& X_WG, const Pose& X_WT, double position_tolerance,
                                  double angle_tolerance);

// (12) finePos ← p_g,i ≠ p_vp: the goal comes from an uncertain estimate (prior or perception)
// that visual servoing has not confirmed, and the target carries image features to servo on.
// A predefined goal (storage place, tool rack) needs no fine positioning.
[[nodiscard]] bool rule_fine_pos(PoseSource goal_source, bool target_has_features);

// (13) putObj_j ← C_{i+1} ≠ C_i: the next step works on another component, so the held one is
// put down now (and only if the robot still holds it).
[[nodiscard]] bool rule_put_obj(std::optional<std::size_t> component_next, std::size_t component_i,
                                bool holding_component_i);

// (14) getObj ← MP ∈ assemblySequence: in assembly the component is fetched from its storage
// first (unless already held).
[[nodiscard]] bool rule_get_obj(planning::PlanSense sense, bool holding_component_i);

}  // namespace maintbot::skills
