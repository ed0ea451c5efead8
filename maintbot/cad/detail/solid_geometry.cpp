#include "maintbot/cad/detail/solid_geometry.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <ElSLib.hxx>
#include <GProp_GProps.hxx>
#include <GeomLib_IsPlanarSurface.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Cylinder.hxx>
#include <numbers>

#include "maintbot/cad/detail/circle_fit.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::cad::internal {
namespace {

Vector3 vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

struct Cylinder {
  Vector3 point, direction;
  double radius = 0.0;
  double residual = 0.0;
};

// Axis from the normals (all square to it), then a circle through the points projected on the
// plane square to it (Kåsa's algebraic fit); nullopt when the samples are no cylinder.
std::optional<Cylinder> fit_cylinder(const std::vector<FaceSample>& samples) {
  if (samples.size() < 6) return std::nullopt;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const FaceSample& s : samples) M += s.n * s.n.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M / static_cast<double>(samples.size()));
  // A cylinder's normals fill a plane: one eigenvalue zero, the next clearly not (a narrow strip
  // of a cylinder is as good as a plane and is left unrecognised).
  if (eig.eigenvalues()[1] < 1e-3) return std::nullopt;
  const Vector3 a = eig.eigenvectors().col(0).normalized();
  for (const FaceSample& s : samples) {
    if (std::abs(s.n.dot(a)) > kAnalyticTolerance) return std::nullopt;
  }
  std::vector<Vector3> points;
  points.reserve(samples.size());
  for (const FaceSample& s : samples) points.push_back(s.p);
  const std::optional<Circle> circle = fit_circle(points, a, samples.front().p);
  if (!circle) return std::nullopt;
  Cylinder c{circle->centre, a, circle->radius, 0.0};
  for (const FaceSample& s : samples) {
    const Vector3 d = s.p - c.point;
    c.residual = std::max(c.residual, std::abs((d - d.dot(a) * a).norm() - c.radius));
  }
  if (c.residual > std::max(kAnalyticTolerance, kRelativeFitTolerance * c.radius)) {
    return std::nullopt;
  }
  return c;
}

// Axial extent of a face on an axis: from its edges (a linear function has its extremes on the
// boundary of a face that wraps the axis).
std::pair<double, double> axial_extent(const TopoDS_Face& face, const Vector3& p,
                                       const Vector3& d) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
    const TopoDS_Edge edge = TopoDS::Edge(e.Current());
    if (BRep_Tool::Degenerated(edge)) continue;
    const BRepAdaptor_Curve curve(edge);
    for (int k = 0; k <= 8; ++k) {
      const double u =
          curve.FirstParameter() + (curve.LastParameter() - curve.FirstParameter()) * k / 8.0;
      const double t = (vec(curve.Value(u).XYZ()) - p).dot(d);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
  }
  return {lo, hi};
}

bool coaxial(const CylinderFeature& a, const Vector3& p, const Vector3& d, double tolerance) {
  if (std::abs(a.direction.dot(d)) < std::cos(model::kModelAngleTolerance)) return false;
  for (const Vector3& q : {a.at(a.t_min), a.at(a.t_max)}) {
    const Vector3 r = q - p;
    if ((r - r.dot(d) * d).norm() > tolerance) return false;
  }
  return true;
}

// Faces of one cylinder (split at seams or by a converter) become one feature.
void add_cylinder_face(std::vector<CylinderFeature>& features, CylinderFeature face, double area) {
  for (CylinderFeature& f : features) {
    if (f.convex != face.convex || std::abs(f.radius - face.radius) > 10 * kAnalyticTolerance ||
        !coaxial(face, f.point, f.direction, 10 * kAnalyticTolerance)) {
      continue;
    }
    const double s = face.direction.dot(f.direction) > 0 ? 1.0 : -1.0;
    const double offset = (face.point - f.point).dot(f.direction);
    double lo = offset + s * face.t_min, hi = offset + s * face.t_max;
    if (lo > hi) std::swap(lo, hi);
    if (lo > f.t_max + 10 * kAnalyticTolerance || hi < f.t_min - 10 * kAnalyticTolerance) continue;
    const double old_area = f.coverage * 2 * std::numbers::pi * f.radius * (f.t_max - f.t_min);
    f.t_min = std::min(f.t_min, lo), f.t_max = std::max(f.t_max, hi);
    f.coverage = (old_area + area) / (2 * std::numbers::pi * f.radius * (f.t_max - f.t_min));
    f.faces.insert(f.faces.end(), face.faces.begin(), face.faces.end());
    f.from_bspline |= face.from_bspline;
    f.fit_residual = std::max(f.fit_residual, face.fit_residual);
    return;
  }
  face.coverage = area / (2 * std::numbers::pi * face.radius * (face.t_max - face.t_min));
  features.push_back(std::move(face));
}

bool is_free_form(GeomAbs_SurfaceType type) {
  return type == GeomAbs_BSplineSurface || type == GeomAbs_BezierSurface ||
         type == GeomAbs_SurfaceOfRevolution || type == GeomAbs_SurfaceOfExtrusion ||
         type == GeomAbs_OffsetSurface || type == GeomAbs_OtherSurface;
}

}  // namespace

namespace {

// A face with only `wire` on it: the same surface and location, so the wire's edges keep their
// curves on it (EmptyCopied).
TopoDS_Face face_of_wire(const TopoDS_Face& face, const TopoDS_Wire& wire) {
  TopoDS_Face out = TopoDS::Face(face.EmptyCopied());
  out.Orientation(TopAbs_FORWARD);
  BRep_Builder().Add(out, wire);
  return out;
}

// One hole of a face: its wire turned round, so that the classifier's inside is the hole, and its
// parameter box.
struct Hole {
  Hole(const TopoDS_Face& of, const TopoDS_Wire& wire)
      : face(face_of_wire(of, TopoDS::Wire(wire.Reversed()))),
        inside(face, BRep_Tool::Tolerance(of)) {
    BRepTools::UVBounds(face, u0, u1, v0, v1);
  }
  [[nodiscard]] bool around(const gp_Pnt2d& uv) const {
    return uv.X() >= u0 && uv.X() <= u1 && uv.Y() >= v0 && uv.Y() <= v1;
  }
  TopoDS_Face face;
  BRepTopAdaptor_FClass2d inside;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};

}  // namespace

// OCCT's classifier tests a point against every wire of the face at once, which costs ~20 µs on a
// plate with 50 holes. A plane with more than kWholeFaceWires wires is classified as its outer
// wire, then only against the holes whose parameter box holds the point.
struct FaceClassifier::Impl {
  static constexpr int kWholeFaceWires = 4;
  explicit Impl(const TopoDS_Face& face) : adaptor(face) {
    TopoDS_Face classified = face;
    if (adaptor.GetType() == GeomAbs_Plane) {
      plane = adaptor.Plane();
      int wires = 0;
      for (TopExp_Explorer e(face, TopAbs_WIRE); e.More(); e.Next()) ++wires;
      if (wires > kWholeFaceWires) {
        const TopoDS_Wire outer = BRepTools::OuterWire(face);
        for (TopExp_Explorer e(face, TopAbs_WIRE); e.More(); e.Next()) {
          if (!e.Current().IsSame(outer)) {
            holes.push_back(std::make_unique<Hole>(face, TopoDS::Wire(e.Current())));
          }
        }
        classified = face_of_wire(face, outer);
      }
    } else {
      projector = new ShapeAnalysis_Surface(BRep_Tool::Surface(face));
    }
    polygon.emplace(classified, BRep_Tool::Tolerance(face));
  }
  BRepAdaptor_Surface adaptor;
  std::optional<BRepTopAdaptor_FClass2d> polygon;  // the face, or its outer wire with `holes`
  std::vector<std::unique_ptr<Hole>> holes;
  std::optional<gp_Pln> plane;
  Handle(ShapeAnalysis_Surface) projector;
};

FaceClassifier::FaceClassifier(const TopoDS_Face& face) : impl_(std::make_unique<Impl>(face)) {}
FaceClassifier::~FaceClassifier() = default;

bool FaceClassifier::contains(const Vector3& p) const {
  const gp_Pnt q(p.x(), p.y(), p.z());
  gp_Pnt2d uv;
  if (impl_->plane) {
    double u = 0, v = 0;
    ElSLib::Parameters(*impl_->plane, q, u, v);
    uv.SetCoord(u, v);
  } else {
    uv = impl_->projector->ValueOfUV(q, kAnalyticTolerance);
  }
  const TopAbs_State state = impl_->polygon->Perform(uv);
  if (state != TopAbs_IN && state != TopAbs_ON) return false;
  // On a hole's rim counts as in the face, as for the whole face.
  return std::none_of(impl_->holes.begin(), impl_->holes.end(), [&](const auto& h) {
    return h->around(uv) && h->inside.Perform(uv) == TopAbs_IN;
  });
}

const std::vector<FaceSample>& SolidFaces::samples_of(int face) {
  auto& s = samples[static_cast<std::size_t>(face)];
  if (s.empty()) s = sample_face(faces[static_cast<std::size_t>(face)], kFaceSamples);
  return s;
}

const FaceClassifier& SolidFaces::classifier_of(int face) {
  auto& c = classifiers[static_cast<std::size_t>(face)];
  if (!c) c = std::make_unique<FaceClassifier>(faces[static_cast<std::size_t>(face)]);
  return *c;
}

std::vector<FaceSample> sample_face(const TopoDS_Face& face, int n) {
  const BRepAdaptor_Surface surface(face);
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  const double du = (u1 - u0) / n, dv = (v1 - v0) / n;
  const bool reversed = face.Orientation() == TopAbs_REVERSED;
  const BRepTopAdaptor_FClass2d classifier(face, BRep_Tool::Tolerance(face));
  std::vector<FaceSample> out;
  out.reserve(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double u = u0 + (i + 0.5) * du, v = v0 + (j + 0.5) * dv;
      if (classifier.Perform(gp_Pnt2d(u, v)) != TopAbs_IN) continue;
      gp_Pnt p;
      gp_Vec su, sv;
      surface.D1(u, v, p, su, sv);
      const gp_Vec n_raw = su.Crossed(sv);
      const double jacobian = n_raw.Magnitude();
      if (jacobian < 1e-12) continue;
      Vector3 normal = vec(n_raw.XYZ()) / jacobian;
      if (reversed) normal = -normal;
      out.push_back({vec(p.XYZ()), normal, jacobian * du * dv});
    }
  }
  return out;
}

SolidGeometry analyse_solid(const TopoDS_Shape& solid, SolidFaces& faces) {
  SolidGeometry g;
  GProp_GProps volume;
  BRepGProp::VolumeProperties(solid, volume);
  g.volume = volume.Mass();
  g.inverted = g.volume < 0.0;
  g.volume = std::abs(g.volume);
  g.centre_of_mass = vec(volume.CentreOfMass().XYZ());
  const gp_Mat I = volume.MatrixOfInertia();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      g.inertia(r, c) = std::abs(volume.Mass()) > 0 ? I.Value(r + 1, c + 1) : 0.0;
  }
  if (g.inverted) g.inertia = -g.inertia;

  Bnd_Box box;
  BRepBndLib::AddOptimal(solid, box, false, false);
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  g.box_min = {x0, y0, z0}, g.box_max = {x1, y1, z1};

  for (TopExp_Explorer e(solid, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face face = TopoDS::Face(e.Current());
    const int index = static_cast<int>(faces.faces.size());
    faces.faces.push_back(face);
    Bnd_Box face_box;
    BRepBndLib::Add(face, face_box);
    faces.boxes.push_back(face_box);
    faces.samples.emplace_back();
    faces.classifiers.emplace_back();

    GProp_GProps surface;
    BRepGProp::SurfaceProperties(face, surface);
    const double area = surface.Mass();
    if (!(area > 1e-9)) continue;
    const BRepAdaptor_Surface adaptor(face);
    const GeomAbs_SurfaceType type = adaptor.GetType();
    const bool free_form = is_free_form(type);
    bool planar = type == GeomAbs_Plane;
    if (free_form)
      planar = GeomLib_IsPlanarSurface(BRep_Tool::Surface(face), kAnalyticTolerance).IsPlanar();
    if (planar) {
      // A plane's normal is the same at every parameter, inside the face or not.
      double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
      BRepTools::UVBounds(face, u0, u1, v0, v1);
      gp_Pnt p;
      gp_Vec su, sv;
      adaptor.D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), p, su, sv);
      Vector3 n = vec(su.Crossed(sv).XYZ());
      if (!(n.norm() > 1e-12)) continue;
      n.normalize();
      if (face.Orientation() == TopAbs_REVERSED) n = -n;
      g.planes.push_back({index, vec(surface.CentreOfMass().XYZ()), n, area,
                          BRep_Tool::Tolerance(face), free_form});
      g.bspline_planes += free_form ? 1 : 0;
      continue;
    }
    if (type != GeomAbs_Cylinder && !free_form) continue;
    const std::vector<FaceSample> samples = sample_face(face, 12);
    if (samples.empty()) continue;
    CylinderFeature f;
    f.faces = {index};
    if (type == GeomAbs_Cylinder) {
      const gp_Cylinder c = adaptor.Cylinder();
      f.point = vec(c.Location().XYZ());
      f.direction = vec(c.Axis().Direction().XYZ());
      f.radius = c.Radius();
    } else {
      const std::optional<Cylinder> c = fit_cylinder(samples);
      if (!c) continue;
      f.point = c->point, f.direction = c->direction, f.radius = c->radius;
      f.from_bspline = true;
      f.fit_residual = c->residual;
      ++g.bspline_cylinders;
      g.worst_fit = std::max(g.worst_fit, c->residual);
    }
    double outward = 0.0;
    for (const FaceSample& s : samples) {
      const Vector3 r = s.p - f.point;
      outward += s.weight * s.n.dot((r - r.dot(f.direction) * f.direction).normalized());
    }
    f.convex = outward > 0.0;
    std::tie(f.t_min, f.t_max) = axial_extent(face, f.point, f.direction);
    if (!(f.t_max - f.t_min > kAnalyticTolerance)) continue;
    add_cylinder_face(g.cylinders, std::move(f), area);
  }
  std::erase_if(g.cylinders,
                [](const CylinderFeature& f) { return f.coverage < kMinCylinderCoverage; });
  g.axis = common_axis(g.cylinders);
  return g;
}

std::optional<std::pair<Vector3, Vector3>> common_axis(
    const std::vector<CylinderFeature>& cylinders) {
  if (cylinders.empty()) return std::nullopt;
  const CylinderFeature& first = cylinders.front();
  const bool one_axis = std::all_of(cylinders.begin(), cylinders.end(), [&](const auto& c) {
    return coaxial(c, first.point, first.direction, 10 * kAnalyticTolerance);
  });
  if (!one_axis) return std::nullopt;
  return std::pair{first.point, first.direction};
}

std::pair<Vector3, Vector3> extent_in_frame(const TopoDS_Shape& solid,
                                            const Eigen::Matrix3d& R_FS) {
  gp_Trsf to_S;  // F coordinates to S coordinates: R_FSᵀ
  const Eigen::Matrix3d R = R_FS.transpose();
  to_S.SetValues(R(0, 0), R(0, 1), R(0, 2), 0, R(1, 0), R(1, 1), R(1, 2), 0, R(2, 0), R(2, 1),
                 R(2, 2), 0);
  const TopoDS_Shape moved = BRepBuilderAPI_Transform(solid, to_S, false).Shape();
  Bnd_Box box;
  BRepBndLib::AddOptimal(moved, box, false, false);
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  return {{x0, y0, z0}, {x1, y1, z1}};
}

}  // namespace maintbot::cad::internal
