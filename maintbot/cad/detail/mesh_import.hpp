// The mesh side of import_cad: a mesh file read (mesh_reader), put in millimetres and the model's
// axes, split into closed shells, each one a solid (mesh_solid) with the cylinders its facets fit
// (fit_mesh_cylinders); and those cylinders added to the solid's B-rep analysis. Private to cad.
#pragma once

#include <filesystem>
#include <vector>

#include "maintbot/cad/detail/occt_reader.hpp"
#include "maintbot/cad/detail/solid_geometry.hpp"
#include "maintbot/cad/detail/triangle_mesh.hpp"
#include "maintbot/cad/import.hpp"

namespace maintbot::cad::internal {

struct MeshImport {
  CadFile cad;  // solids in mm, the model's axes (glTF's +Y up turned to +Z)
  std::vector<std::vector<MeshCylinder>> cylinders;  // per solid
  std::vector<int> triangles;                        // per solid
  std::vector<ReportItem> found, guessed;            // units, axes, orientation
};

// Throws InputError naming the file: not a mesh, an empty scene, a shell that is not a closed
// surface. `options.units` gives the unit of a format without one (STL, OBJ; default mm).
[[nodiscard]] MeshImport read_mesh_import(const std::filesystem::path& file,
                                          const ImportOptions& options);

// A mesh solid's fitted cylinders become CylinderFeatures (with their residuals), the planar
// faces that are their facets are dropped, and every plane gets its flatness (the largest distance
// of its vertices from it) as its fit residual.
void add_mesh_features(SolidGeometry& geometry, const SolidFaces& faces,
                       const std::vector<MeshCylinder>& cylinders, int triangles);

}  // namespace maintbot::cad::internal
