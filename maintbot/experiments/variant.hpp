// Scenario variants: the real world deviates from the CAD prior in ways the prior's uncertainty
// does not cover, so that perception has something to find (issue 8: "one screw missing and one
// part displaced"). A variant edits the world the simulator is built from; the prior handed to
// perception and planning stays the scenario's model.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::experiments {

struct ScenarioVariant {
  std::string name;                 // empty: the nominal world
  std::vector<std::size_t> absent;  // components not in the world (indices of the prior)
  // A rigid motion in the assembly frame A (X_AC' = T_A X_AC) of `moved`: the displaced part
  // and what travels with it.
  Pose T_A = Pose::Identity();
  std::size_t displaced = 0;  // the part the variant is about (meaningful when !moved.empty())
  std::vector<std::size_t> moved;
  std::string description;

  [[nodiscard]] bool nominal() const { return absent.empty() && moved.empty(); }
};

inline constexpr std::string_view kMissingScrewVariant = "missing_screw";
inline constexpr std::string_view kMissingPartVariant = "missing_part";

// "missing_screw": the first screw that fastens a part is gone, and the part has swivelled by
// `angle_rad` (default 6 degrees: three times the scenarios' 2-degree uncertainty and beyond
// perception's 4-degree "displaced" threshold) about the axis of another screw that still holds
// it (about its own z-axis when there is none), carrying every part that sits on it. The motion
// keeps every remaining contact geometrically true (the pivot screw turns about its own axis), so
// the simulator's world is consistent. Throws InputError when the scenario has no screwed part.
[[nodiscard]] ScenarioVariant missing_screw_variant(const model::Assembly& prior,
                                                    double angle_rad = 0.10471975511965977);

// "missing_part" (the fault of issue 9): missing_screw where the scenario has a screw that
// fastens a part, else its first removable component is gone (nothing else moves).
[[nodiscard]] ScenarioVariant missing_part_variant(const model::Assembly& prior);

// Throws InputError for an unknown name; "" or "none" is the nominal world.
[[nodiscard]] ScenarioVariant make_variant(const model::Assembly& prior, std::string_view name);

// The world of `truth` (the prior, possibly randomized) with the variant applied.
[[nodiscard]] model::Assembly apply_variant(const model::Assembly& truth,
                                            const ScenarioVariant& variant);

}  // namespace maintbot::experiments
