// Geometric validation of a model (issue 19, item 6): the features a contact pairs must touch.
// Assembly's own validation checks references and that directions agree (within 1°); this checks
// positions, from the geometry the model has (feature points, directions, the box and cylinder
// shapes), contact by contact:
//  - planar: the two face planes coincide: neither a gap nor interpenetration along the normal;
//  - concentric and screwed: the two axes are coaxial (offset of either axis' point from the
//    other axis' line); for a screw, that is the screw on its hole's axis;
//  - screwed: the thread is no longer than either component is along the axis;
//  - point: the point lies on the other side's plane (or point);
//  - every contact: each feature lies on (or in) its component's shape, and the two shapes touch
//    (their bounding boxes, the separating-axis test).
// The tolerances are an engineer's: 0.5 mm by default (docs/assembly-format.md).
#pragma once

#include <string>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::model {

struct GeometryTolerances {
  double distance = 0.0005;  // m: gap, interpenetration, axis offset, thread overhang, distance
};

// Whether a geometric issue is an error (the default; loading throws InputError) or accepted
// as a warning (`--lenient`).
enum class GeometryPolicy { kStrict, kLenient };

enum class GeometryIssueKind {
  kPlanesApart,      // a gap between congruent planes
  kPlanesPenetrate,  // interpenetration beyond the tolerance
  kAxesOffset,       // concentric or screwed axes not coaxial
  kThreadTooLong,    // thread_length longer than a component along the axis
  kPointOffFeature,  // a point contact's point away from the other side
  kFeatureOffShape,  // a feature outside its component's shape
  kShapesApart,      // the two components' shapes do not touch
};

struct GeometryIssue {
  GeometryIssueKind kind = GeometryIssueKind::kPlanesApart;
  std::string contact;    // the offending contact's name
  SourceLocation where;   // the contact's place in assembly.yaml
  double measured = 0.0;  // m: the gap, depth, offset, length or distance found
  double limit = 0.0;     // m: what it was held against (the tolerance, or the length allowed)
  std::string message;    // names the contact, both components, the figures and the tolerance

  // "file:line:col: message".
  [[nodiscard]] std::string located() const;
};

// Every issue of every contact, in the order of the contacts; empty when the model is sound.
[[nodiscard]] std::vector<GeometryIssue> check_geometry(const Assembly& assembly,
                                                        const GeometryTolerances& tolerances = {});

// Throws InputError at the first issue's location (its message says how many more there are);
// does nothing for a sound model.
void require_geometry(const Assembly& assembly, const GeometryTolerances& tolerances = {});

}  // namespace maintbot::model
