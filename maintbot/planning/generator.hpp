// Seeded synthetic assemblies for benchmarks and property tests: stacks (columns of boxes, some
// levels screwed to the one below, some capped by a peg), grids of screwed plates (each plate held
// by two or four screws, some with a push-in hose), and trees (parts lying on their parent, some
// screwed to it), or a mix of the three side by side on one base. Every component has exactly the
// features its contacts use, so the model validates; the geometry is plausible, not CAD.
#pragma once

#include <cstddef>
#include <cstdint>

#include "maintbot/model/assembly.hpp"

namespace maintbot::planning {

enum class GeneratedKind { kStacks, kScrewedGrid, kTree, kMixed };

struct GeneratorOptions {
  GeneratedKind kind = GeneratedKind::kMixed;
  std::size_t parts = 100;  // removable components, exactly (one base comes on top)
  std::uint64_t seed = 1;
};

// Throws std::invalid_argument for parts == 0.
[[nodiscard]] model::AssemblyData generate_assembly_data(const GeneratorOptions& options);
[[nodiscard]] model::Assembly generate_assembly(const GeneratorOptions& options);

}  // namespace maintbot::planning
