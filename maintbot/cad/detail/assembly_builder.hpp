// From measured solids and their touches to the relational model: component names, kinds,
// frames and shapes, fasteners and their threads, features and contacts, masses, storage poses,
// tools, and the report of what was found and what was guessed. Private to cad.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "maintbot/cad/detail/solid_geometry.hpp"
#include "maintbot/cad/detail/touches.hpp"
#include "maintbot/cad/import.hpp"

namespace maintbot::cad::internal {

struct MeasuredSolid {
  std::string name;      // unique (unique_component_names)
  std::string source;    // tree path in the file
  std::string material;  // "" if none
  SolidGeometry geometry;
};

// Tight bounds of solid i along the columns of a rotation (extent_in_frame).
using ExtentInFrame =
    std::function<std::pair<Vector3, Vector3>(std::size_t, const Eigen::Matrix3d&)>;

// Thread engagement: a shank in a coaxial bore within this radial clearance (mm) is screwed.
inline constexpr double kThreadClearance = 0.05;
// A nominal diameter read from a shank (or a tap drill from a bore) within this (mm).
inline constexpr double kIsoDiameterTolerance = 0.1;

[[nodiscard]] ImportResult build_assembly(const std::vector<MeasuredSolid>& solids,
                                          const Touches& touches, const ExtentInFrame& extent,
                                          const ImportOptions& options, ImportReport report);

// Names made model-safe ([a-z0-9_-]) and unique: a name used more than once gets the solid's
// position in the file's tree as a suffix ("1001_2_1"), so the names stay stable across
// re-imports of the same file.
[[nodiscard]] std::vector<std::string> unique_component_names(
    const std::vector<std::string>& names, const std::vector<std::vector<int>>& index_paths);

// Default density (kg/m³) for a material name (steel, aluminium, brass ...), nullopt if unknown.
[[nodiscard]] std::optional<double> density_of_material(std::string_view material);

}  // namespace maintbot::cad::internal
