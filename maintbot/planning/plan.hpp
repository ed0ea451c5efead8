// Symbolic plans of the paper's section IV-A / V-B: a linear, monotone sequence (3)
// ⟨MP_0(C_i, τ_j), ..., MP_N(C_m, τ_n)⟩ of manipulation primitives applied to components with a
// tool. The task planner produces them; the skills interpreter decomposes them into skill
// primitives at run time.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string_view>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::planning {

// Σ = {move, twist, put, pull}.
enum class Mp { kMove, kTwist, kPut, kPull };

// Symbolic degree of freedom of a component with respect to the parts still present [24].
enum class Sdof { kFix, kLin, kRot, kFits, kAgpp, kFree };

enum class PlanSense { kDisassembly, kAssembly };

[[nodiscard]] std::string_view to_string(Mp mp);
[[nodiscard]] std::string_view to_string(Sdof sdof);
[[nodiscard]] std::string_view to_string(PlanSense sense);

struct PlanStep {
  Mp mp = Mp::kMove;
  std::size_t component = 0;  // index into the Assembly's components
  model::ToolKind tool = model::ToolKind::kGripper;
  // Unit world direction of the component's motion in this step. Disassembly: the direction it
  // leaves in (out of the thread or bore, away from its support); assembly: the direction it moves
  // to be joined, the opposite.
  Vector3 direction_W = Vector3::UnitZ();
  // Distance (m) along direction_W over which the component stays in contact (thread length,
  // insertion depth; 0 when it is free at once).
  double travel = 0.0;
  // Thread pitch (m per revolution) for twist; 0 otherwise. A twist of a right-hand thread turns
  // counter-clockwise about direction_W when disassembling, clockwise when assembling.
  double pitch = 0.0;
  // The sdof of the component just before this step (what made the planner choose this MP).
  Sdof sdof = Sdof::kFree;
  // Distance (m) along direction_W until the component touches no axis contact any more
  // (>= travel): a screw turned out of its thread may still run in a bore above it.
  double clear_travel = 0.0;
};

struct Plan {
  PlanSense sense = PlanSense::kDisassembly;
  std::vector<PlanStep> steps;
};

// The inverse of one primitive: the same MP, component, tool, travel and pitch, moving the other
// way (direction_W negated). twist unscrews ↔ screws in, pull extracts ↔ inserts, move lifts
// away ↔ brings back, put stores ↔ takes from storage (rule (14), getObj).
[[nodiscard]] PlanStep inverted(const PlanStep& step);
// The plan reversed with every primitive inverted, and the opposite sense.
[[nodiscard]] Plan inverse(const Plan& plan);

// getTool APs (rule (9)) when the plans run one after the other from `start_tool`: one each time
// a step needs another tool than the one on the flange, the first included without a tool.
[[nodiscard]] std::size_t tool_fetches(std::initializer_list<const Plan*> plans,
                                       std::optional<model::ToolKind> start_tool = {});

}  // namespace maintbot::planning
