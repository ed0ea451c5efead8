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
#include <utility>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/perception/localization.hpp"

namespace maintbot::perception {

struct FusedAssembly {
  model::AssemblyData data;
  std::vector<std::optional<std::size_t>> index_of;  // prior component -> fused (none: dropped)
};

// Throws InputError when an observation names a component the prior does not have.
[[nodiscard]] FusedAssembly fuse(const model::Assembly& prior,
                                 std::span<const Observation> observations);

[[nodiscard]] std::vector<std::size_t> absent_components(std::span<const Observation> observations);
[[nodiscard]] std::vector<std::pair<std::size_t, Pose>> displaced_components(
    std::span<const Observation> observations);

}  // namespace maintbot::perception
