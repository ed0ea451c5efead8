// CAD in (issue 19): a STEP or IGES assembly read through Open CASCADE, or an STL, OBJ or glTF
// mesh read through assimp, becomes the relational model of model/assembly.hpp. Every solid
// instance is a component with its exact volume, centre of mass and inertia; contacts are
// extracted from the B-rep (coplanar opposite faces, coaxial cylinders, threads, touching edges);
// fasteners are recognised by shape, name and ISO 261. A mesh goes through the same analysis:
// coplanar triangles merged into planar faces, cylinders fitted to strips of facets. The report
// says what was found, what was guessed and what is left to the user. Tolerances and rules:
// docs/cad-import.md. OCCT and assimp stay behind this header.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/cad/overrides.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::cad {

enum class LengthUnit { kMillimetre, kMetre, kInch };

// "mm", "m", "in"; nullopt for anything else.
[[nodiscard]] std::optional<LengthUnit> parse_length_unit(std::string_view text);
[[nodiscard]] double metres_per(LengthUnit unit);

struct ImportOptions {
  // kg/m³ for every solid, instead of the per-material default (steel, 7850, without one).
  std::optional<double> density_kg_m3;
  // Reinterprets the file's lengths in this unit instead of the one the file declares; the unit
  // of a mesh format that declares none (STL, OBJ; millimetres without it).
  std::optional<LengthUnit> units;
  Overrides overrides;
};

// What the import measured for one solid, in SI units and the assembly frame of the model.
struct SolidReport {
  std::string component;  // the unique name it got in the model
  std::string source;     // its path in the file's assembly tree ("root/left/1001")
  std::string material;   // the file's material name, "" if none
  double volume_m3 = 0.0;
  double density_kg_m3 = 0.0;
  double mass_kg = 0.0;
  Vector3 centre_of_mass_A = Vector3::Zero();
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  // about the centre of mass, A axes
  std::string shape_note;             // how the model's shape approximates the B-rep
  int bspline_planes = 0;             // B-spline faces recognised as planes
  int bspline_cylinders = 0;          // B-spline faces recognised as cylinders (fit)
  int mesh_triangles = 0;             // a mesh solid: its triangles (0 for a B-rep)
  int mesh_cylinders = 0;             // a mesh solid: cylinders fitted to its facets
  double worst_cylinder_fit_m = 0.0;  // largest residual of the B-spline and mesh fits
};

// What the geometry says about one extracted contact (0 where it does not apply).
struct ContactReport {
  std::string contact;
  model::ContactType type = model::ContactType::kPlanar;
  double overlap_area_m2 = 0.0;           // planar: area of the faces' overlap
  double clearance_m = 0.0;               // concentric, screwed: bore radius − shaft radius
  double axial_overlap_m = 0.0;           // concentric, screwed: length the cylinders share
  Vector3 direction_A = Vector3::Zero();  // planar: a's outward normal; axes: the axis
  bool from_bspline = false;              // a feature came from a B-spline face
  bool from_mesh = false;       // inferred from mesh facets (planes merged, cylinders fit)
  double fit_residual_m = 0.0;  // from_mesh: the worst of its features' fit residuals
};

// One line of the report: a finding, a guess or a question for the user, with its subject.
struct ReportItem {
  std::string subject;  // component or contact name, or "" for the whole file
  std::string text;
};

struct ImportReport {
  std::string file;
  std::string format;      // "STEP", "IGES", "STL", "OBJ" or "glTF"
  std::string file_units;  // as the file declares them ("MILLIMETRE", "INCH", ...; glTF "METRE"),
                           // "" when it declares none (STL, OBJ: see guessed)
  double metres_per_file_unit = 0.001;
  std::vector<SolidReport> solids;
  std::vector<ContactReport> contacts;
  std::vector<ReportItem> found;      // contacts and fasteners extracted from the geometry
  std::vector<ReportItem> guessed;    // values the import chose (pitch, density, tool, storage ...)
  std::vector<ReportItem> to_decide;  // what the user must still check or give
  std::vector<std::string> overrides_applied;
};

struct ImportResult {
  model::AssemblyData data;  // valid: model::Assembly accepts it
  ImportReport report;
};

// Throws InputError naming the file for anything that is not a readable CAD assembly of closed
// solids (an unknown extension, a file the reader rejects, no solid, an open shell, an empty
// scene, a mesh that is not watertight).
[[nodiscard]] ImportResult import_cad(const std::filesystem::path& file,
                                      const ImportOptions& options = {});

}  // namespace maintbot::cad
