// Kåsa's algebraic circle fit of points projected on the plane square to an axis: the one
// least-squares step the B-rep and the mesh cylinder recognition share. Private to cad.
#pragma once

#include <Eigen/LU>
#include <cmath>
#include <optional>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::cad::internal {

struct Circle {
  Vector3 centre = Vector3::Zero();  // on the axis through `origin`'s plane
  double radius = 0.0;
};

// Minimises Σ (x² + y² + D x + E y + F)² in the plane square to the unit `axis`, coordinates taken
// from `origin`; nullopt when the points fix no circle (collinear, too few, not finite).
[[nodiscard]] inline std::optional<Circle> fit_circle(const std::vector<Vector3>& points,
                                                      const Vector3& axis, const Vector3& origin) {
  if (points.size() < 3) return std::nullopt;
  const Vector3 e1 = any_orthogonal(axis).normalized();
  const Vector3 e2 = axis.cross(e1);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vector3 b = Vector3::Zero();
  for (const Vector3& p : points) {
    const Vector3 d = p - origin;
    const double x = d.dot(e1), y = d.dot(e2);
    const Vector3 row(x, y, 1.0);
    A += row * row.transpose();
    b -= row * (x * x + y * y);
  }
  const Vector3 sol = A.fullPivLu().solve(b);
  const double cx = -0.5 * sol[0], cy = -0.5 * sol[1];
  const double r2 = cx * cx + cy * cy - sol[2];
  if (!(r2 > 0.0) || !sol.allFinite()) return std::nullopt;
  return Circle{origin + cx * e1 + cy * e2, std::sqrt(r2)};
}

}  // namespace maintbot::cad::internal
