// Sample assemblies written as STEP files with OCCT, for the tests, the benchmark and the
// README's import example: real holes cut into real solids, named instances placed in an XCAF
// assembly, the file written by STEPCAFControl_Writer.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

namespace maintbot::cad {

enum class Sample {
  kHousingPlate,      // a housing, a plate on it, four M5 screws through the plate into the housing
  kShaftGear,         // a shaft along x with a collar, a gear against it, a retaining ring
  kBracketBoltNut,    // a bracket on a base plate, an M8 bolt through both, a nut below
  kConvertedHousing,  // kHousingPlate as B-spline surfaces, in inches, screws named "1001" in
                      // two sub-assemblies
  kOpenShell,         // a box missing its top face: not a closed solid
  kGrid,              // `count` plates on a base, each held by one screw (count/2 plates)
};

// Name as the sample program takes it ("housing", "shaft", "bracket", "converted", "open",
// "grid"); nullopt if unknown.
[[nodiscard]] std::optional<Sample> sample_from_name(std::string_view name);

// `solids`: about how many solids kGrid has (ignored by the others). A file named .igs or .iges
// is written as IGES (solids as MSBO) instead.
void write_sample_step(Sample sample, const std::filesystem::path& file, int solids = 100);

}  // namespace maintbot::cad
