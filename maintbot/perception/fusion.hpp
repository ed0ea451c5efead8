// Fusion of observations with the CAD prior: the model handed to the planner follows reality.
// Two forms, for the two ways a planner can take it:
//  - fuse(): a new AssemblyData without the absent components (and every contact they were in),
//    displaced components at their observed pose (X_AC = X_WA^-1 X_WC). Indices change; the
//    index map says how.
//  - absent_components() / displaced_components(): prior indices, the form of the task planner's
//    planning::Observations {absent, displaced{component, X_WC}}, which keeps the prior's indices.
// A base component is never dropped: the machine does not go missing, a failed view of it is a
// perception failure the caller must see (it stays in the model and is listed as absent).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/perception/localization.hpp"

namespace maintbot::perception {

// A contact of the prior that cannot hold at the observed poses: its features are no longer
// parallel (concentric, screwed) or opposite (planar) within the model's angle tolerance, as
// with a screw seen tilted in its thread. It is left out of the fused model.
struct BrokenContact {
  std::size_t contact = 0;  // index into the prior's contacts
  std::string name;
  std::size_t component_a = 0;  // prior indices
  std::size_t component_b = 0;
  double angle_rad = 0.0;  // between the axes, or off opposite for planes
};

struct FusedAssembly {
  model::AssemblyData data;
  std::vector<std::optional<std::size_t>> index_of;  // prior component -> fused (none: dropped)
  std::vector<BrokenContact> broken;                 // dropped because the poses contradict them
};

// Displaced components keep their observed pose whatever it is; a contact it contradicts is
// dropped and listed in `broken` (the caller decides what that means for the plan), so the fused
// data is always a valid model. Throws InputError only when an observation names a component the
// prior does not have.
[[nodiscard]] FusedAssembly fuse(const model::Assembly& prior,
                                 std::span<const Observation> observations);

[[nodiscard]] std::vector<std::size_t> absent_components(std::span<const Observation> observations);
[[nodiscard]] std::vector<std::pair<std::size_t, Pose>> displaced_components(
    std::span<const Observation> observations);

}  // namespace maintbot::perception
