// The decomposition of the paper's section V-C as data, to be read beside the paper: the decision
// rules (9)–(14) as objects that carry their equation number, formula, label and predicate, and
// the general sequences (4)–(6) as slot tables. The interpreter walks the tables at run time and
// evaluates each rule against the live state when it reaches the slot the rule guards, so the
// program follows the state at run time, not the state at planning; `maintbot program` prints
// them.
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "maintbot/core/pose.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/skills/primitive.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::skills {

// ---- decision rules (9)–(14): r(c_1, ..., c_j) → {true, false} ---------------------------------

// What the paper says of one rule, and what the interpreter writes on the APs it decides.
struct Rule {
  int equation;              // (9) … (14)
  std::string_view ap;       // the skill primitive it inserts
  std::string_view formula;  // as the paper prints it
  std::string_view reading;  // how we read it where the paper is brief
  std::string_view label;    // on every AP it decides (ApRecord, journal, report)
};

// (9) The step needs a tool and the flange carries another one or none. (The paper writes
// tool_i = ∅ for "no tool yet"; with the live state that is the mounted tool.)
struct GetToolRule : Rule {
  [[nodiscard]] bool operator()(std::optional<std::size_t> tool_i,
                                std::optional<std::size_t> mounted) const;
};

// (10) The next step needs another tool, or there is no next step. Each disjunct has its label.
struct PutToolRule : Rule {
  std::string_view label_last;  // when (MP_{i+1} = ∅) decided: there is no next step
  [[nodiscard]] bool operator()(std::optional<std::size_t> tool_i,
                                std::optional<std::size_t> tool_next, bool is_last_step) const;
  [[nodiscard]] std::string_view label_for(bool is_last_step) const {
    return is_last_step ? label_last : label;
  }
};

// (11) The robot is not yet at the goal, within the tolerances.
struct RoughPosRule : Rule {
  [[nodiscard]] bool operator()(const Pose& X_WG, const Pose& X_WT, double position_tolerance,
                                double angle_tolerance) const;
};

// (12) The goal comes from an uncertain estimate (prior or perception) that visual servoing has
// not confirmed, and the target carries image features to servo on. A predefined goal (storage
// place, tool rack) needs no fine positioning.
struct FinePosRule : Rule {
  [[nodiscard]] bool operator()(PoseSource goal_source, bool target_has_features) const;
};

// (13) The next step works on another component (or there is none), so the held one is put
// down now, and only if the robot still holds it.
struct PutObjRule : Rule {
  [[nodiscard]] bool operator()(std::optional<std::size_t> component_next, std::size_t component_i,
                                bool holding_component_i) const;
};

// (14) In assembly the component is fetched from its storage first, unless already held.
struct GetObjRule : Rule {
  [[nodiscard]] bool operator()(planning::PlanSense sense, bool holding_component_i) const;
};

inline constexpr GetToolRule kGetToolRule{{9, "getTool", "(tool_i ≠ tool_{i−1}) ∨ (tool_i = ∅)",
                                           "another tool or none on the flange",
                                           "(9) tool_i != tool_{i-1}"}};
inline constexpr PutToolRule kPutToolRule{
    {10, "putTool", "(tool_{i+1} ≠ tool_i) ∨ (MP_{i+1} = ∅)",
     "the next step needs another tool, or there is none", "(10) tool_{i+1} != tool_i"},
    "(10) MP_{i+1} = {}"};
inline constexpr RoughPosRule kRoughPosRule{{11, "roughPos", "p_g,i = p_robot",
                                             "read as ≠: the robot is not yet at the goal",
                                             "(11) p_g != p_robot"}};
inline constexpr FinePosRule kFinePosRule{
    {12, "finePos", "p_g,i = p_vp",
     "read as ≠: an uncertain goal not yet confirmed by servoing, on a target with features",
     "(12) p_g != p_vp"}};
inline constexpr PutObjRule kPutObjRule{{13, "putObj_j", "C_{i+1} ≠ C_i",
                                         "the next step works on another component (or none)",
                                         "(13) C_{i+1} != C_i"}};
inline constexpr GetObjRule kGetObjRule{{14, "getObj", "MP ∈ assemblySequence",
                                         "in assembly, fetch the component unless it is held",
                                         "(14) MP in assemblySequence"}};

// All six, in the paper's order.
inline constexpr std::array<const Rule*, 6> kRules{&kGetToolRule, &kPutToolRule, &kRoughPosRule,
                                                   &kFinePosRule, &kPutObjRule,  &kGetObjRule};

// The rule whose label (or (10)'s label_last) `label` is; nullptr for any other label.
[[nodiscard]] const Rule* rule_of_label(std::string_view label);

// ---- general sequences (4)–(6) ------------------------------------------------------------------

// The part of a manipulation primitive's general sequence (4)–(6) a skill primitive belongs to;
// also where a failed one is re-entered.
enum class ApPhase { kTool, kGetObj, kMove, kProcess, kPut, kPutTool };
[[nodiscard]] std::string_view to_string(ApPhase phase);

// How often a slot is called, as the paper writes it: x once, [x] at most once, {x} at least once.
enum class Multiplicity { kOnce, kAtMostOnce, kAtLeastOnce };

// The skill primitives a slot can produce.
class ApKinds {
 public:
  constexpr ApKinds(std::initializer_list<ApKind> kinds) {
    for (const ApKind k : kinds) bits_ |= 1u << static_cast<unsigned>(k);
  }
  [[nodiscard]] constexpr bool contains(ApKind kind) const {
    return (bits_ >> static_cast<unsigned>(kind) & 1u) != 0;
  }
  // "getTool putTool", in ApKind's order.
  [[nodiscard]] std::string describe() const;

 private:
  unsigned bits_ = 0;
};

// Which slot: the interpreter dispatches on it (names repeat in the paper: (4) has two moves).
enum class SlotId {
  kGetTool,        // (4) [getTool_i]
  kGetObj,         // (4) [getObj]
  kMoveToWork,     // (4) move, to the pre-pose of the work: (5)
  kProcessObj,     // (4) {processObj_1} … {processObj_n}: the steps of the MP's process
  kMoveToStorage,  // (4) move, with the component to its storage place: (5)
  kPut,            // (4) put: (6)
  kPutTool,        // (4) [putTool_i]
  kRoughPos,       // (5) [roughPos]
  kFinePos,        // (5) [finePos]
  kPutObj,         // (6) [putObj_j]
  kRelease,        // (6) [move]: the release move off the part just let go of
};

struct Slot {
  SlotId id;
  std::string_view name;      // as the paper writes it
  Multiplicity multiplicity;  // as the paper writes it
  ApKinds kinds;              // the APs it can produce
  const Rule* rule;           // the rule that guards it, whose label its APs carry; nullptr: none
  // Where a failed MP re-enters to run this slot again; nullopt for (5)'s slots, which run in
  // the phase of the move they stand for (the approach, a fetch or a carry to storage).
  std::optional<ApPhase> phase;
  int expands;  // the sequence it stands for, 5 (move) or 6 (put); 0 when it is an AP itself
};

struct Sequence {
  int equation;         // (4), (5) or (6)
  std::string_view mp;  // the manipulation primitives it decomposes
  std::span<const Slot> slots;
};

namespace internal {
// (4) MP^C(∀τ, ∀C) → [getTool_i] [getObj] move {processObj_1} … {processObj_n} move put
// [putTool_i]. The interpreter adds to getTool the putTool of a different tool left on the
// flange (labelled by (10)); (13) decides the carry to storage and the put together.
inline constexpr std::array<Slot, 7> kSequence4Slots{{
    {SlotId::kGetTool,
     "getTool_i",
     Multiplicity::kAtMostOnce,
     {ApKind::kGetTool, ApKind::kPutTool},
     &kGetToolRule,
     ApPhase::kTool,
     0},
    {SlotId::kGetObj,
     "getObj",
     Multiplicity::kAtMostOnce,
     {ApKind::kRoughPos, ApKind::kGetObj},
     &kGetObjRule,
     ApPhase::kGetObj,
     0},
    {SlotId::kMoveToWork,
     "move",
     Multiplicity::kOnce,
     {ApKind::kRoughPos, ApKind::kFinePos},
     nullptr,
     ApPhase::kMove,
     5},
    {SlotId::kProcessObj,
     "processObj",
     Multiplicity::kAtLeastOnce,
     {ApKind::kProcess},
     nullptr,
     ApPhase::kProcess,
     0},
    {SlotId::kMoveToStorage,
     "move",
     Multiplicity::kOnce,
     {ApKind::kRoughPos},
     &kPutObjRule,
     ApPhase::kPut,
     5},
    {SlotId::kPut,
     "put",
     Multiplicity::kOnce,
     {ApKind::kPutObj, ApKind::kRelease},
     &kPutObjRule,
     ApPhase::kPut,
     6},
    {SlotId::kPutTool,
     "putTool_i",
     Multiplicity::kAtMostOnce,
     {ApKind::kPutTool},
     &kPutToolRule,
     ApPhase::kPutTool,
     0},
}};
// (5) move(∀τ, ∀C) → [roughPos] [finePos].
inline constexpr std::array<Slot, 2> kSequence5Slots{{
    {SlotId::kRoughPos,
     "roughPos",
     Multiplicity::kAtMostOnce,
     {ApKind::kRoughPos},
     &kRoughPosRule,
     std::nullopt,
     0},
    {SlotId::kFinePos,
     "finePos",
     Multiplicity::kAtMostOnce,
     {ApKind::kFinePos},
     &kFinePosRule,
     std::nullopt,
     0},
}};
// (6) put(∀τ, ∀C) → [putObj_j] [move]. The release move always follows a putObj (it takes the
// open gripper off the part); it carries (11)'s label.
inline constexpr std::array<Slot, 2> kSequence6Slots{{
    {SlotId::kPutObj,
     "putObj_j",
     Multiplicity::kAtMostOnce,
     {ApKind::kPutObj},
     &kPutObjRule,
     ApPhase::kPut,
     0},
    {SlotId::kRelease,
     "move",
     Multiplicity::kAtMostOnce,
     {ApKind::kRelease},
     &kRoughPosRule,
     ApPhase::kPut,
     0},
}};
}  // namespace internal

// (4) decomposes the process-dependent MP^C = {MP} \ {move, put}; the interpreter also expands
// our plan's `move` of a free part with it (its process: grasp and lift). An explicit put MP
// runs (4)'s tool slots, getObj (assembly: its inverse, the fetch) and the carry and put (6).
inline constexpr Sequence kSequence4{4, "MP^C", internal::kSequence4Slots};
inline constexpr Sequence kSequence5{5, "move", internal::kSequence5Slots};
inline constexpr Sequence kSequence6{6, "put", internal::kSequence6Slots};
inline constexpr std::array<const Sequence*, 3> kSequences{&kSequence4, &kSequence5, &kSequence6};

// The slot `id` in the sequence that holds it.
[[nodiscard]] const Slot& slot_of(SlotId id);
// The slot as the paper writes it: "[getTool_i]", "{processObj}", "move".
[[nodiscard]] std::string notation(const Slot& slot);
// The label of a processObj AP: "(4) processObj twist".
[[nodiscard]] std::string process_label(planning::Mp mp);

}  // namespace maintbot::skills
