// Where two solids touch, from their B-reps (mm, file frame): opposite coplanar planar faces
// with their overlap area, coaxial cylinders (a shaft in a bore) with their clearance and axial
// overlap, and touching that is neither (along edges or at points). Private to cad.
#pragma once

#include <TopoDS_Shape.hxx>
#include <vector>

#include "maintbot/cad/detail/solid_geometry.hpp"

namespace maintbot::cad::internal {

struct TouchTolerances {
  double gap = 0.01;           // mm: coplanar, coaxial, touching (plus the faces' tolerances)
  double min_overlap = 1.0;    // mm²: a smaller planar overlap is a point (edge) contact
  double max_clearance = 0.5;  // mm, or max_clearance_ratio of the shaft radius if larger
  double max_clearance_ratio = 0.1;
  double max_interference_ratio = 0.2;  // of the shaft radius: a thread modelled at its core
};

struct PlanarTouch {
  std::size_t a = 0, b = 0;              // solids
  std::size_t plane_a = 0, plane_b = 0;  // indices into their SolidGeometry::planes
  double area = 0.0;                     // mm² of overlap
  Vector3 centroid = Vector3::Zero();    // of the overlap
};

struct CoaxialTouch {
  std::size_t shaft = 0, bore = 0;  // solids
  std::size_t shaft_cylinder = 0, bore_cylinder = 0;
  double clearance = 0.0;           // mm, radial (negative: the shaft is larger than the bore)
  double overlap = 0.0;             // mm of axial overlap
  double t_min = 0.0, t_max = 0.0;  // the overlap along the shaft cylinder's axis
};

struct PointTouch {
  std::size_t a = 0, b = 0;
  Vector3 p = Vector3::Zero();
  Vector3 n_a = Vector3::UnitZ();  // outward from a
  bool normal_from_face = true;    // false: from the centres of mass (edge on edge)
};

struct Touches {
  std::vector<PlanarTouch> planar;
  std::vector<CoaxialTouch> coaxial;
  std::vector<PointTouch> point;
};

[[nodiscard]] Touches find_touches(const std::vector<TopoDS_Shape>& solids,
                                   const std::vector<SolidGeometry>& geometry,
                                   std::vector<SolidFaces>& faces,
                                   const TouchTolerances& tolerances = {});

}  // namespace maintbot::cad::internal
