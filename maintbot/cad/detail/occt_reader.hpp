// STEP and IGES files read through OCCT's XDE (XCAF): the assembly tree walked with names,
// instances and placements, every solid instance placed in the file's frame. Lengths are in
// millimetres (OCCT's session unit); the file's own unit is reported. Private to cad.
#pragma once

#include <TopoDS_Shape.hxx>
#include <filesystem>
#include <gp_Trsf.hxx>
#include <string>
#include <vector>

namespace maintbot::cad::internal {

struct SolidInstance {
  std::string name;             // the instance's (else the product's) name, "" if the file has none
  std::string path;             // names along the tree, "/"-separated
  std::vector<int> index_path;  // 1-based position at every level (a stable tiebreak)
  std::string material;         // the file's material name for it, "" if none
  TopoDS_Shape solid;           // a closed solid, placed, in mm
  gp_Trsf placement;            // its part frame in the file frame (mm)
};

struct CadFile {
  std::string format;      // "STEP" or "IGES"
  std::string file_units;  // "MILLIMETRE", "INCH", ... ("" when the file does not say)
  double mm_per_file_unit = 1.0;
  std::vector<SolidInstance> solids;
};

// OCCT reports through its messenger on stdout by default; `--json` keeps stdout for the one
// document, so its printers go (once, for the whole process).
void silence_occt();

// Throws InputError naming the file: an unknown extension, a file the reader rejects, no solid
// at all, or a shell that is not closed.
[[nodiscard]] CadFile read_cad_file(const std::filesystem::path& file);

}  // namespace maintbot::cad::internal
