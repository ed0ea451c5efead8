// Fasteners by name and by ISO 261: what a component's name says it is (English and German),
// the metric coarse series, and a pitch or diameter written in the name ("M5x0.8", "M8").
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace maintbot::cad {

enum class FastenerName { kNone, kScrew, kBolt, kNut };

// screw, Schraube, bolt, Bolzen, nut, Mutter (any case, anywhere in the name; Schraubenmutter
// and "hex nut" are nuts).
[[nodiscard]] FastenerName fastener_from_name(std::string_view name);

struct IsoThread {
  double nominal_diameter_mm = 0.0;
  double pitch_mm = 0.0;  // coarse
};

// ISO 261 coarse series, M1 to M64.
[[nodiscard]] std::span<const IsoThread> iso_coarse_threads();

// The coarse thread whose nominal diameter is within tolerance_mm of the diameter.
[[nodiscard]] std::optional<IsoThread> iso_coarse_by_nominal(double diameter_mm,
                                                             double tolerance_mm);
// The coarse thread whose tap-drill diameter (nominal − pitch, how tapped holes are often
// modelled) is within tolerance_mm of the diameter.
[[nodiscard]] std::optional<IsoThread> iso_coarse_by_tap_drill(double diameter_mm,
                                                               double tolerance_mm);

// "M5", "m8x1.25", "ISO4762-M5x16": the nominal diameter and, when written as MdxP with P below
// d/2 (a pitch, not a length), the pitch.
struct NamedThread {
  double nominal_diameter_mm = 0.0;
  std::optional<double> pitch_mm;
};
[[nodiscard]] std::optional<NamedThread> thread_from_name(std::string_view name);

}  // namespace maintbot::cad
