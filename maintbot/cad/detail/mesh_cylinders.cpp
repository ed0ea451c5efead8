// Cylinders fitted to strips of mesh facets (detail/triangle_mesh.hpp): a triangulated cylinder is
// a ring of flat facets whose normals are all square to its axis and whose vertices lie on one
// circle. The strip is grown over edges whose facets differ by at most kMaxFacetAngle_deg, the axis
// is the normals' direction of least spread, the circle Kåsa's fit of the vertices.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include "maintbot/cad/detail/circle_fit.hpp"
#include "maintbot/cad/detail/triangle_mesh.hpp"

namespace maintbot::cad::internal {
namespace {

constexpr double kPi = std::numbers::pi;
// Facets within this angle of each other are coplanar: no step around the axis.
constexpr double kCoplanarCos = 1.0 - 1e-9;
// The normals must spread in a plane (the second eigenvalue of Σ a n nᵀ / Σ a): a flat or nearly
// flat patch is no cylinder. Half a turn gives about 0.5.
constexpr double kMinNormalSpread = 0.05;

struct Facets {
  std::vector<Vector3> normal;
  std::vector<double> area;
  std::vector<std::array<int, 3>> neighbour;  // across edge k (from corner k to k + 1)
};

Facets facets_of(const TriangleMesh& mesh) {
  Facets f;
  const std::size_t n = mesh.triangles.size();
  f.normal.resize(n), f.area.resize(n), f.neighbour.assign(n, {-1, -1, -1});
  std::unordered_map<std::uint64_t, std::pair<int, int>> edge;  // directed edge -> triangle, side
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Vector3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vector3 c = (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                          .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
    f.area[i] = 0.5 * c.norm();
    f.normal[i] = c.normalized();
    for (int k = 0; k < 3; ++k) {
      const auto from = static_cast<std::uint32_t>(t[k]);
      const auto to = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      edge[(std::uint64_t{from} << 32) | to] = {static_cast<int>(i), k};
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto from = static_cast<std::uint32_t>(t[k]);
      const auto to = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      const auto it = edge.find((std::uint64_t{to} << 32) | from);
      if (it != edge.end()) f.neighbour[i][static_cast<std::size_t>(k)] = it->second.first;
    }
  }
  return f;
}

// Connected strips of facets, neighbours within kMaxFacetAngle_deg; the largest angle met inside.
std::vector<std::pair<std::vector<int>, double>> strips_of(const Facets& f) {
  const double cos_limit = std::cos((kMaxFacetAngle_deg + 0.1) * kPi / 180.0);
  std::vector<int> strip(f.normal.size(), -1);
  std::vector<std::pair<std::vector<int>, double>> out;
  for (std::size_t seed = 0; seed < f.normal.size(); ++seed) {
    if (strip[seed] >= 0) continue;
    const int id = static_cast<int>(out.size());
    auto& [members, angle] = out.emplace_back(std::vector<int>{static_cast<int>(seed)}, 0.0);
    strip[seed] = id;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const auto i = static_cast<std::size_t>(members[k]);
      for (const int j : f.neighbour[i]) {
        if (j < 0) continue;
        const double c = f.normal[i].dot(f.normal[static_cast<std::size_t>(j)]);
        if (c < cos_limit) continue;
        if (c < kCoplanarCos) angle = std::max(angle, std::acos(std::min(1.0, c)));
        if (strip[static_cast<std::size_t>(j)] >= 0) continue;
        strip[static_cast<std::size_t>(j)] = id;
        members.push_back(j);
      }
    }
  }
  return out;
}

std::optional<MeshCylinder> fit_strip(const TriangleMesh& mesh, const Facets& f,
                                      const std::vector<int>& members, double facet_angle,
                                      double min_coverage) {
  if (members.size() < 3 || !(facet_angle > 0.0)) return std::nullopt;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  double area = 0.0;
  for (const int i : members) {
    const auto k = static_cast<std::size_t>(i);
    M += f.area[k] * f.normal[k] * f.normal[k].transpose();
    area += f.area[k];
  }
  if (!(area > 0.0)) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M / area);
  if (eig.eigenvalues()[1] < kMinNormalSpread) return std::nullopt;
  const Vector3 axis = eig.eigenvectors().col(0).normalized();
  for (const int i : members) {
    if (std::abs(f.normal[static_cast<std::size_t>(i)].dot(axis)) > kMeshAxisTolerance) {
      return std::nullopt;
    }
  }
  std::vector<char> used(mesh.vertices.size(), 0);
  std::vector<Vector3> points;
  Vector3 origin = Vector3::Zero();
  for (const int i : members) {
    for (const int v : mesh.triangles[static_cast<std::size_t>(i)]) {
      if (used[static_cast<std::size_t>(v)]) continue;
      used[static_cast<std::size_t>(v)] = 1;
      points.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
      origin += points.back();
    }
  }
  origin /= static_cast<double>(points.size());
  const std::optional<Circle> circle = fit_circle(points, axis, origin);
  if (!circle) return std::nullopt;

  MeshCylinder c;
  c.triangles = members;
  c.point = circle->centre;
  c.direction = axis;
  c.radius = circle->radius;
  c.facet_angle = facet_angle;
  // The facets' sagitta: how far a facet's middle lies inside the circle through its corners.
  const double sagitta = c.radius * (1.0 - std::cos(0.5 * facet_angle));
  c.tolerance = std::max(kMeshMinFitTolerance, kSagittaFraction * sagitta);
  const Vector3 e1 = any_orthogonal(axis).normalized();
  const Vector3 e2 = axis.cross(e1);
  std::vector<double> angles;
  c.t_min = std::numeric_limits<double>::infinity(), c.t_max = -c.t_min;
  for (const Vector3& p : points) {
    const Vector3 d = p - c.point;
    const double t = d.dot(axis);
    const Vector3 radial = d - t * axis;
    c.residual = std::max(c.residual, std::abs(radial.norm() - c.radius));
    c.t_min = std::min(c.t_min, t), c.t_max = std::max(c.t_max, t);
    angles.push_back(std::atan2(radial.dot(e2), radial.dot(e1)));
  }
  if (c.residual > c.tolerance || !(c.t_max - c.t_min > kMeshMinFitTolerance)) return std::nullopt;
  // The turn the vertices span: all of it when no gap between them is wider than a facet.
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * kPi - angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
  c.coverage = gap <= facet_angle * (1.0 + 1e-6) ? 1.0 : 1.0 - gap / (2 * kPi);
  if (c.coverage < min_coverage) return std::nullopt;
  double outward = 0.0;
  for (const int i : members) {
    const auto k = static_cast<std::size_t>(i);
    const auto& t = mesh.triangles[k];
    const Vector3 centroid = (mesh.vertices[static_cast<std::size_t>(t[0])] +
                              mesh.vertices[static_cast<std::size_t>(t[1])] +
                              mesh.vertices[static_cast<std::size_t>(t[2])]) /
                             3.0;
    const Vector3 d = centroid - c.point;
    outward += f.area[k] * f.normal[k].dot((d - d.dot(axis) * axis).normalized());
  }
  c.convex = outward > 0.0;
  return c;
}

}  // namespace

std::vector<MeshCylinder> fit_mesh_cylinders(const TriangleMesh& mesh, double min_coverage) {
  const Facets f = facets_of(mesh);
  std::vector<MeshCylinder> out;
  for (const auto& [members, angle] : strips_of(f)) {
    if (auto c = fit_strip(mesh, f, members, angle, min_coverage)) out.push_back(std::move(*c));
  }
  return out;
}

}  // namespace maintbot::cad::internal
