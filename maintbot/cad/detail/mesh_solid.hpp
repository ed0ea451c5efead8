// A closed, outward-oriented triangle mesh (mm) as an OCCT solid: one planar face per triangle
// sharing the mesh's vertices and edges, then ShapeUpgrade_UnifySameDomain merges coplanar
// neighbours into planar faces, so the B-rep analysis (analyse_solid, find_touches) sees a mesh's
// flat sides as it sees a STEP file's. Private to cad.
#pragma once

#include <TopoDS_Shape.hxx>

#include "maintbot/cad/detail/triangle_mesh.hpp"

namespace maintbot::cad::internal {

// Coplanar: triangle planes within these of each other are merged (mm, rad). Float coordinates
// of a 1 m part are good to about 1e-4 mm.
inline constexpr double kMeshPlaneTolerance = 1e-4;
inline constexpr double kMeshPlaneAngle = 1e-5;

// Throws std::runtime_error (OCCT's failures included) if a face cannot be built or the shell is
// not closed; the mesh passed closed_surface_problem, so that should not happen.
[[nodiscard]] TopoDS_Shape solid_from_mesh(const TriangleMesh& mesh);

}  // namespace maintbot::cad::internal
