// One solid's exact properties and its analytic features, from the B-rep (mm, file frame):
// volume, centre of mass and inertia (GProp), planar faces and cylindrical features. Planes and
// cylinders carried as B-spline (or other free-form) surfaces are recognised within a tolerance:
// planes by GeomLib_IsPlanarSurface, cylinders by a fit to sampled points (docs/cad-import.md).
#pragma once

#include <Bnd_Box.hxx>
#include <Eigen/Core>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::cad::internal {

// Tolerances of the recognition, in mm (docs/cad-import.md).
inline constexpr double kAnalyticTolerance = 1e-3;     // plane flatness, cylinder fit residual
inline constexpr double kRelativeFitTolerance = 1e-4;  // of the radius, for large cylinders
inline constexpr double kMinCylinderCoverage = 0.5;    // of the full turn: fillets are not axes
inline constexpr int kFaceSamples = 40;                // per parameter direction

struct FaceSample {
  Vector3 p = Vector3::Zero();
  Vector3 n = Vector3::UnitZ();  // outward unit normal of the material
  double weight = 0.0;           // area it stands for (mm²)
};

struct PlanarFace {
  int face = 0;  // index into SolidFaces
  Vector3 centroid = Vector3::Zero();
  Vector3 normal = Vector3::UnitZ();  // outward
  double area = 0.0;                  // mm²
  double tolerance = 0.0;             // the face's own B-rep tolerance (mm)
  bool from_bspline = false;
  bool from_mesh = false;     // merged from coplanar mesh triangles
  double fit_residual = 0.0;  // mm: a mesh plane's flatness (largest vertex distance)
};

struct CylinderFeature {
  std::vector<int> faces;
  Vector3 point = Vector3::Zero();  // on the axis
  Vector3 direction = Vector3::UnitZ();
  double radius = 0.0;
  bool convex = true;               // a shaft (material inside), else a bore
  double t_min = 0.0, t_max = 0.0;  // axial extent, along direction from point
  double coverage = 0.0;            // fraction of the full turn the faces cover
  bool from_bspline = false;
  bool from_mesh = false;     // fitted to a strip of mesh facets (fit_mesh_cylinders)
  double fit_residual = 0.0;  // mm, 0 for analytic cylinders

  [[nodiscard]] Vector3 at(double t) const { return point + t * direction; }
};

struct SolidGeometry {
  double volume = 0.0;  // mm³
  Vector3 centre_of_mass = Vector3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // mm⁵ (unit density), about the centre
  std::vector<PlanarFace> planes;
  std::vector<CylinderFeature> cylinders;           // those covering at least kMinCylinderCoverage
  std::optional<std::pair<Vector3, Vector3>> axis;  // point, direction: every cylinder coaxial
  Vector3 box_min = Vector3::Zero(), box_max = Vector3::Zero();  // file frame
  int bspline_planes = 0, bspline_cylinders = 0;
  int mesh_triangles = 0, mesh_cylinders = 0;  // a solid read from a mesh
  double worst_fit = 0.0;                      // mm, of the B-spline and mesh cylinder fits
  bool inverted = false;                       // the file's solid was inside out (negative volume)
};

// Whether points lie in a face: projected to its parameters (analytically on a plane) and tested
// against a polygon of its wires (BRepTopAdaptor_FClass2d), built once for many queries.
class FaceClassifier {
 public:
  explicit FaceClassifier(const TopoDS_Face& face);
  ~FaceClassifier();
  FaceClassifier(const FaceClassifier&) = delete;
  FaceClassifier& operator=(const FaceClassifier&) = delete;
  [[nodiscard]] bool contains(const Vector3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct SolidFaces {
  std::vector<TopoDS_Face> faces;
  std::vector<Bnd_Box> boxes;
  // Made when a face is first compared with another (find_touches).
  std::vector<std::vector<FaceSample>> samples;
  std::vector<std::unique_ptr<FaceClassifier>> classifiers;

  const std::vector<FaceSample>& samples_of(int face);
  const FaceClassifier& classifier_of(int face);
};

[[nodiscard]] SolidGeometry analyse_solid(const TopoDS_Shape& solid, SolidFaces& faces);

// The axis every cylinder lies on (within 10 kAnalyticTolerance), nullopt if there is none: the
// solid's axis of SolidGeometry::axis.
[[nodiscard]] std::optional<std::pair<Vector3, Vector3>> common_axis(
    const std::vector<CylinderFeature>& cylinders);

// Tight bounds of the solid along the columns of R_FS (axes of a frame S in the file frame F):
// min and max corners in S's axes (mm).
[[nodiscard]] std::pair<Vector3, Vector3> extent_in_frame(const TopoDS_Shape& solid,
                                                          const Eigen::Matrix3d& R_FS);

// Weighted samples of a face on a regular parameter grid, only those inside the face.
[[nodiscard]] std::vector<FaceSample> sample_face(const TopoDS_Face& face, int n);

}  // namespace maintbot::cad::internal
