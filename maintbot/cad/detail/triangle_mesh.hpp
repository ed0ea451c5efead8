// Triangle meshes as the mesh import sees them (docs/cad-import.md, "Meshes"): corners welded
// into shared vertices, split into connected shells, each checked to be a closed, consistently
// oriented surface; and cylinders fitted to strips of facets. Plain Eigen, no assimp, no OCCT
// (the fuzz harness builds this without either). Private to cad.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::cad::internal {

struct TriangleMesh {
  std::vector<Vector3> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

// Corners (three per triangle) welded where they are bitwise equal: a mesh format writes a shared
// corner with the same digits every time. Triangles with a repeated vertex are dropped.
[[nodiscard]] TriangleMesh weld(const std::vector<Vector3>& corners);

// The connected pieces of a mesh (triangles sharing a vertex), in order of their first triangle.
[[nodiscard]] std::vector<TriangleMesh> split_shells(const TriangleMesh& mesh);

// Why the mesh is not the closed surface of a solid, nullopt when it is: a coordinate that is not
// finite, a triangle without area, an edge of one triangle only (open, not watertight), an edge
// of more than two, or two neighbours that disagree about which side is outside.
[[nodiscard]] std::optional<std::string> closed_surface_problem(const TriangleMesh& mesh);

// Volume enclosed by a closed mesh (divergence theorem): negative when its triangles face inward.
[[nodiscard]] double signed_volume(const TriangleMesh& mesh);

// Every triangle turned the other way round.
void flip(TriangleMesh& mesh);

// Cylinder recognition on meshes (mm; docs/cad-import.md).
// Facets of one strip differ by at most this angle: a full turn needs at least 12 facets.
inline constexpr double kMaxFacetAngle_deg = 30.0;
// Every facet normal of a strip within this of square to the axis (sin of ~0.6°).
inline constexpr double kMeshAxisTolerance = 0.01;
// Accepted residual: max(kMeshMinFitTolerance, kSagittaFraction · the facets' sagitta).
inline constexpr double kMeshMinFitTolerance = 1e-3;  // mm
inline constexpr double kSagittaFraction = 0.5;

struct MeshCylinder {
  std::vector<int> triangles;
  Vector3 point = Vector3::Zero();  // on the axis
  Vector3 direction = Vector3::UnitZ();
  double radius = 0.0;              // of the circle through the vertices
  bool convex = true;               // a shaft (material inside), else a bore
  double t_min = 0.0, t_max = 0.0;  // axial extent along direction from point
  double coverage = 0.0;            // fraction of the full turn the vertices span
  double residual = 0.0;            // largest distance of a vertex from the fitted cylinder
  double tolerance = 0.0;           // what the residual had to stay within
  double facet_angle = 0.0;         // the strip's largest angle between neighbouring facets (rad)
};

// Strips of facets (neighbours within kMaxFacetAngle_deg, not all coplanar) whose normals are all
// square to one axis and whose vertices lie on one circle around it within the tolerance, covering
// at least `min_coverage` of a turn. The mesh must be closed (closed_surface_problem).
[[nodiscard]] std::vector<MeshCylinder> fit_mesh_cylinders(const TriangleMesh& mesh,
                                                           double min_coverage);

}  // namespace maintbot::cad::internal
