#include "maintbot/model/geometry_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

namespace maintbot::model {
namespace {

// Half the width of a shape (centred on its frame's origin) along the unit direction u_C.
double half_width(const Shape& shape, const Vector3& u_C) {
  if (shape.type == ShapeType::kBox) return 0.5 * shape.box_size.cwiseProduct(u_C).cwiseAbs().sum();
  return 0.5 * shape.length * std::abs(u_C.z()) + shape.radius * u_C.head<2>().norm();
}

// Distance from p_C to the shape (0 inside).
double distance_to_shape(const Shape& shape, const Vector3& p_C) {
  if (shape.type == ShapeType::kBox) {
    return (p_C.cwiseAbs() - 0.5 * shape.box_size).cwiseMax(0.0).norm();
  }
  const double radial = std::max(p_C.head<2>().norm() - shape.radius, 0.0);
  const double axial = std::max(std::abs(p_C.z()) - 0.5 * shape.length, 0.0);
  return std::hypot(radial, axial);
}

// Distance from the line p_C + t·u_C to the shape: the distance along the line is convex in t,
// so a ternary search over a span that holds the nearest point finds its minimum.
double line_distance_to_shape(const Shape& shape, const Vector3& p_C, const Vector3& u_C) {
  const double reach = shape.type == ShapeType::kBox ? 0.5 * shape.box_size.norm()
                                                     : std::hypot(shape.radius, 0.5 * shape.length);
  const double t0 = -p_C.dot(u_C);  // the line's point nearest the shape's centre
  double lo = t0 - reach;
  double hi = t0 + reach;
  for (int i = 0; i < 100; ++i) {
    const double m1 = lo + (hi - lo) / 3.0;
    const double m2 = hi - (hi - lo) / 3.0;
    if (distance_to_shape(shape, p_C + m1 * u_C) < distance_to_shape(shape, p_C + m2 * u_C)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return distance_to_shape(shape, p_C + 0.5 * (lo + hi) * u_C);
}

// A lower bound on the distance between two shapes: the largest gap between their projections
// on the separating-axis candidates of two boxes (each frame's axes and their cross products).
// Exact projections, so shapes that touch never show a gap.
double shape_separation(const Shape& a, const Pose& X_WA, const Shape& b, const Pose& X_WB) {
  std::vector<Vector3> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(X_WA.linear().col(i));
    axes.push_back(X_WB.linear().col(i));
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vector3 c = X_WA.linear().col(i).cross(X_WB.linear().col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  }
  const Vector3 d = X_WB.translation() - X_WA.translation();
  double separation = -std::numeric_limits<double>::infinity();
  for (const Vector3& u : axes) {
    const double gap = std::abs(d.dot(u)) - half_width(a, X_WA.linear().transpose() * u) -
                       half_width(b, X_WB.linear().transpose() * u);
    separation = std::max(separation, gap);
  }
  return separation;
}

double line_offset(const Vector3& p, const Vector3& q, const Vector3& u) {
  const Vector3 v = p - q;
  return (v - v.dot(u) * u).norm();
}

std::string mm(double metres) { return fmt::format("{:.3f} mm", metres * 1e3); }

class ContactChecker {
 public:
  ContactChecker(const Assembly& assembly, const GeometryTolerances& tolerances,
                 std::vector<GeometryIssue>& issues)
      : assembly_(assembly), tol_(tolerances.distance), issues_(issues) {}

  void check(const Contact& k) {
    contact_ = &k;
    const std::size_t before = issues_.size();
    check_feature_on_shape(k.component_a, k.feature_a);
    check_feature_on_shape(k.component_b, k.feature_b);
    switch (k.type) {
      case ContactType::kPlanar:
        check_planes();
        break;
      case ContactType::kConcentric:
        check_axes();
        break;
      case ContactType::kScrewed:
        check_axes();
        check_thread_length();
        break;
      case ContactType::kPoint:
        check_point();
        break;
    }
    // The shapes' gap only when nothing more telling was found.
    if (issues_.size() == before) check_shapes_touch();
  }

 private:
  const Component& component(std::size_t c) const { return assembly_.component(c); }
  const Feature& feature(std::size_t c, std::size_t f) const { return component(c).features[f]; }
  std::string feature_name(std::size_t c, std::size_t f) const {
    return fmt::format("{}.{}", component(c).name, feature(c, f).name);
  }

  void report(GeometryIssueKind kind, double measured, double limit, const std::string& what) {
    const Contact& k = *contact_;
    issues_.push_back(
        {kind, k.name, k.where, measured, limit,
         fmt::format("contact '{}' between '{}' and '{}': {}", k.name,
                     component(k.component_a).name, component(k.component_b).name, what)});
  }

  // A plane must cut (or bound) its shape, an axis pass through it, a point lie in it.
  void check_feature_on_shape(std::size_t c, std::size_t f) {
    if (!checked_features_.insert({c, f}).second) return;
    const Shape& shape = component(c).shape;
    const Feature& feat = feature(c, f);
    double off = 0.0;
    std::string what;
    switch (feat.type) {
      case FeatureType::kPlane:
        off = std::abs(feat.n_C.dot(feat.p_CF)) - half_width(shape, feat.n_C);
        what = "plane";
        break;
      case FeatureType::kAxis:
        off = line_distance_to_shape(shape, feat.p_CF, feat.n_C);
        what = "axis";
        break;
      case FeatureType::kPoint:
        off = distance_to_shape(shape, feat.p_CF);
        what = "point";
        break;
    }
    if (off > tol_) {
      report(GeometryIssueKind::kFeatureOffShape, off, tol_,
             fmt::format("{} '{}' lies {} outside the {} of '{}' (tolerance {})", what,
                         feature_name(c, f), mm(off), to_string(shape.type), component(c).name,
                         mm(tol_)));
    }
  }

  // Congruent planes: B's face lies on A's, neither above it (a gap) nor below (inside A).
  void check_planes() {
    const Contact& k = *contact_;
    const Vector3 p_a = assembly_.feature_point_W(k.component_a, k.feature_a);
    const Vector3 p_b = assembly_.feature_point_W(k.component_b, k.feature_b);
    const Vector3 n = (assembly_.feature_direction_W(k.component_a, k.feature_a) -
                       assembly_.feature_direction_W(k.component_b, k.feature_b))
                          .normalized();
    const double gap = (p_b - p_a).dot(n);  // > 0: apart, < 0: interpenetrating
    const std::string planes =
        fmt::format("planes '{}' and '{}'", feature_name(k.component_a, k.feature_a),
                    feature_name(k.component_b, k.feature_b));
    if (gap > tol_) {
      report(GeometryIssueKind::kPlanesApart, gap, tol_,
             fmt::format("{} are {} apart, a gap (tolerance {})", planes, mm(gap), mm(tol_)));
    } else if (gap < -tol_) {
      report(GeometryIssueKind::kPlanesPenetrate, -gap, tol_,
             fmt::format("{} interpenetrate by {} (tolerance {})", planes, mm(-gap), mm(tol_)));
    }
  }

  // Coaxial: each axis' point lies on the other axis' line (the directions agree already).
  void check_axes() {
    const Contact& k = *contact_;
    const Vector3 p_a = assembly_.feature_point_W(k.component_a, k.feature_a);
    const Vector3 p_b = assembly_.feature_point_W(k.component_b, k.feature_b);
    const Vector3 u_a = assembly_.feature_direction_W(k.component_a, k.feature_a);
    const Vector3 u_b = assembly_.feature_direction_W(k.component_b, k.feature_b);
    const double offset = std::max(line_offset(p_b, p_a, u_a), line_offset(p_a, p_b, u_b));
    if (offset <= tol_) return;
    const std::string a = feature_name(k.component_a, k.feature_a);
    const std::string b = feature_name(k.component_b, k.feature_b);
    if (k.type == ContactType::kScrewed) {
      report(GeometryIssueKind::kAxesOffset, offset, tol_,
             fmt::format("'{}' is {} off the axis of '{}', not coaxial (tolerance {})", a,
                         mm(offset), b, mm(tol_)));
    } else {
      report(GeometryIssueKind::kAxesOffset, offset, tol_,
             fmt::format("axes '{}' and '{}' are {} apart, not coaxial (tolerance {})", a, b,
                         mm(offset), mm(tol_)));
    }
  }

  // The engaged thread fits in the screw, and in the part it is screwed into.
  void check_thread_length() {
    const Contact& k = *contact_;
    const Vector3 u_W = assembly_.feature_direction_W(k.component_a, k.feature_a);
    std::size_t shortest = k.component_a;
    double shortest_length = std::numeric_limits<double>::infinity();
    for (const std::size_t c : {k.component_a, k.component_b}) {
      const Vector3 u_C = assembly_.X_WC(c).linear().transpose() * u_W;
      const double length = 2.0 * half_width(component(c).shape, u_C);
      // A screw's own length counts first when both are as short.
      if (length < shortest_length ||
          (length == shortest_length && component(c).kind == ComponentKind::kScrew)) {
        shortest = c;
        shortest_length = length;
      }
    }
    if (k.thread_length <= shortest_length + tol_) return;
    const Component& c = component(shortest);
    report(GeometryIssueKind::kThreadTooLong, k.thread_length, shortest_length,
           fmt::format("thread_length {} is longer than {} '{}' is along the axis ({}; tolerance "
                       "{})",
                       mm(k.thread_length), c.kind == ComponentKind::kScrew ? "screw" : "component",
                       c.name, mm(shortest_length), mm(tol_)));
  }

  // The point lies on the other side's plane, or on its point.
  void check_point() {
    const Contact& k = *contact_;
    const bool a_is_point = feature(k.component_a, k.feature_a).type == FeatureType::kPoint;
    const auto [cp, fp] =
        a_is_point ? std::pair{k.component_a, k.feature_a} : std::pair{k.component_b, k.feature_b};
    const auto [cq, fq] =
        a_is_point ? std::pair{k.component_b, k.feature_b} : std::pair{k.component_a, k.feature_a};
    const Vector3 d = assembly_.feature_point_W(cp, fp) - assembly_.feature_point_W(cq, fq);
    const bool on_plane = feature(cq, fq).type == FeatureType::kPlane;
    const double distance =
        on_plane ? std::abs(d.dot(assembly_.feature_direction_W(cq, fq))) : d.norm();
    if (distance <= tol_) return;
    report(GeometryIssueKind::kPointOffFeature, distance, tol_,
           fmt::format("point '{}' is {} off {} '{}' (tolerance {})", feature_name(cp, fp),
                       mm(distance), on_plane ? "plane" : "point", feature_name(cq, fq), mm(tol_)));
  }

  void check_shapes_touch() {
    const Contact& k = *contact_;
    const double gap =
        shape_separation(component(k.component_a).shape, assembly_.X_WC(k.component_a),
                         component(k.component_b).shape, assembly_.X_WC(k.component_b));
    if (gap <= tol_) return;
    report(GeometryIssueKind::kShapesApart, gap, tol_,
           fmt::format("their shapes are at least {} apart, they do not touch (tolerance {})",
                       mm(gap), mm(tol_)));
  }

  const Assembly& assembly_;
  double tol_;
  std::vector<GeometryIssue>& issues_;
  const Contact* contact_ = nullptr;
  std::set<std::pair<std::size_t, std::size_t>> checked_features_;
};

}  // namespace

std::string GeometryIssue::located() const {
  const std::string prefix = where.to_string();
  return prefix.empty() ? message : fmt::format("{}: {}", prefix, message);
}

std::vector<GeometryIssue> check_geometry(const Assembly& assembly,
                                          const GeometryTolerances& tolerances) {
  std::vector<GeometryIssue> issues;
  ContactChecker checker(assembly, tolerances, issues);
  for (const Contact& k : assembly.contacts()) checker.check(k);
  return issues;
}

void require_geometry(const Assembly& assembly, const GeometryTolerances& tolerances) {
  const std::vector<GeometryIssue> issues = check_geometry(assembly, tolerances);
  if (issues.empty()) return;
  const GeometryIssue& first = issues.front();
  std::string message = first.message;
  if (issues.size() > 1) {
    message += fmt::format(" (and {} more geometric error{})", issues.size() - 1,
                           issues.size() > 2 ? "s" : "");
  }
  throw InputError(first.where, message, first.contact);
}

}  // namespace maintbot::model
