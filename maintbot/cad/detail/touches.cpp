#include "maintbot/cad/detail/touches.hpp"

#include <BRepAdaptor_Surface.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRep_Tool.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>

#include "maintbot/model/assembly.hpp"

namespace maintbot::cad::internal {
namespace {

Vector3 vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

bool boxes_meet(const SolidGeometry& a, const SolidGeometry& b, double gap) {
  return (a.box_min.array() <= b.box_max.array() + gap).all() &&
         (b.box_min.array() <= a.box_max.array() + gap).all();
}

// Overlap of two opposite coplanar faces: the smaller face's samples that lie in the other (a
// quadrature on its parameter grid, kFaceSamples² points).
void planar_touches(std::size_t a, std::size_t b, const SolidGeometry& ga, const SolidGeometry& gb,
                    SolidFaces& fa, SolidFaces& fb, const TouchTolerances& tol,
                    std::vector<PlanarTouch>& out) {
  const double cos_angle = std::cos(model::kModelAngleTolerance);
  for (std::size_t i = 0; i < ga.planes.size(); ++i) {
    const PlanarFace& pa = ga.planes[i];
    for (std::size_t j = 0; j < gb.planes.size(); ++j) {
      const PlanarFace& pb = gb.planes[j];
      const double gap = tol.gap + pa.tolerance + pb.tolerance;
      if (pa.normal.dot(pb.normal) > -cos_angle) continue;
      if (std::abs((pb.centroid - pa.centroid).dot(pa.normal)) > gap) continue;
      Bnd_Box box_a = fa.boxes[static_cast<std::size_t>(pa.face)];
      box_a.Enlarge(gap);
      if (box_a.IsOut(fb.boxes[static_cast<std::size_t>(pb.face)])) continue;
      // The smaller face's samples, tested against the larger face.
      const bool a_smaller = pa.area <= pb.area;
      const FaceClassifier& other =
          a_smaller ? fb.classifier_of(pb.face) : fa.classifier_of(pa.face);
      const std::vector<FaceSample>& samples =
          a_smaller ? fa.samples_of(pa.face) : fb.samples_of(pb.face);
      PlanarTouch t{a, b, i, j, 0.0, Vector3::Zero()};
      for (const FaceSample& s : samples) {
        if (!other.contains(s.p)) continue;
        t.area += s.weight;
        t.centroid += s.weight * s.p;
      }
      if (t.area < tol.min_overlap) continue;
      t.centroid /= t.area;
      out.push_back(t);
    }
  }
}

void coaxial_touches(std::size_t s, std::size_t h, const SolidGeometry& shaft,
                     const SolidGeometry& holder, const TouchTolerances& tol,
                     std::vector<CoaxialTouch>& out) {
  const double cos_angle = std::cos(model::kModelAngleTolerance);
  for (std::size_t i = 0; i < shaft.cylinders.size(); ++i) {
    const CylinderFeature& c = shaft.cylinders[i];
    if (!c.convex) continue;
    for (std::size_t j = 0; j < holder.cylinders.size(); ++j) {
      const CylinderFeature& b = holder.cylinders[j];
      if (b.convex || std::abs(c.direction.dot(b.direction)) < cos_angle) continue;
      const double clearance = b.radius - c.radius;
      const double max_clearance = std::max(tol.max_clearance, tol.max_clearance_ratio * c.radius);
      if (clearance > max_clearance + tol.gap ||
          clearance < -tol.max_interference_ratio * c.radius - tol.gap) {
        continue;
      }
      // Both ends of the shaft's axis on the bore's axis.
      bool on_axis = true;
      for (const Vector3& q : {c.at(c.t_min), c.at(c.t_max)}) {
        const Vector3 r = q - b.point;
        on_axis &= (r - r.dot(b.direction) * b.direction).norm() <= tol.gap;
      }
      if (!on_axis) continue;
      double b0 = (b.at(b.t_min) - c.point).dot(c.direction);
      double b1 = (b.at(b.t_max) - c.point).dot(c.direction);
      if (b0 > b1) std::swap(b0, b1);
      const double lo = std::max(c.t_min, b0), hi = std::min(c.t_max, b1);
      if (hi - lo <= tol.gap) continue;
      out.push_back({s, h, i, j, clearance, hi - lo, lo, hi});
    }
  }
}

Vector3 outward_normal(const TopoDS_Shape& support, double u, double v) {
  const TopoDS_Face face = TopoDS::Face(support);
  gp_Pnt p;
  gp_Vec su, sv;
  BRepAdaptor_Surface(face).D1(u, v, p, su, sv);
  Vector3 n = vec(su.Crossed(sv).XYZ()).normalized();
  return face.Orientation() == TopAbs_REVERSED ? Vector3(-n) : n;
}

std::optional<PointTouch> point_touch(std::size_t a, std::size_t b, const TopoDS_Shape& sa,
                                      const TopoDS_Shape& sb, const SolidGeometry& ga,
                                      const SolidGeometry& gb, const TouchTolerances& tol) {
  BRepExtrema_DistShapeShape distance(sa, sb);
  if (!distance.IsDone() || distance.NbSolution() == 0 || distance.Value() > tol.gap) {
    return std::nullopt;
  }
  PointTouch t;
  t.a = a, t.b = b;
  t.p = 0.5 * (vec(distance.PointOnShape1(1).XYZ()) + vec(distance.PointOnShape2(1).XYZ()));
  double u = 0, v = 0;
  if (distance.SupportTypeShape2(1) == BRepExtrema_IsInFace) {
    distance.ParOnFaceS2(1, u, v);
    t.n_a = -outward_normal(distance.SupportOnShape2(1), u, v);
  } else if (distance.SupportTypeShape1(1) == BRepExtrema_IsInFace) {
    distance.ParOnFaceS1(1, u, v);
    t.n_a = outward_normal(distance.SupportOnShape1(1), u, v);
  } else {
    t.n_a = (gb.centre_of_mass - ga.centre_of_mass).normalized();
    t.normal_from_face = false;
  }
  return t;
}

}  // namespace

Touches find_touches(const std::vector<TopoDS_Shape>& solids,
                     const std::vector<SolidGeometry>& geometry, std::vector<SolidFaces>& faces,
                     const TouchTolerances& tolerances) {
  Touches out;
  for (std::size_t a = 0; a < solids.size(); ++a) {
    for (std::size_t b = a + 1; b < solids.size(); ++b) {
      if (!boxes_meet(geometry[a], geometry[b], tolerances.gap)) continue;
      const std::size_t planar_before = out.planar.size();
      const std::size_t coaxial_before = out.coaxial.size();
      planar_touches(a, b, geometry[a], geometry[b], faces[a], faces[b], tolerances, out.planar);
      coaxial_touches(a, b, geometry[a], geometry[b], tolerances, out.coaxial);
      coaxial_touches(b, a, geometry[b], geometry[a], tolerances, out.coaxial);
      if (out.planar.size() != planar_before || out.coaxial.size() != coaxial_before) continue;
      if (auto t = point_touch(a, b, solids[a], solids[b], geometry[a], geometry[b], tolerances)) {
        out.point.push_back(*t);
      }
    }
  }
  return out;
}

}  // namespace maintbot::cad::internal
