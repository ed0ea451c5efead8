#include "maintbot/cad/detail/triangle_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>

namespace maintbot::cad::internal {
namespace {

std::uint64_t edge_key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

TriangleMesh weld(const std::vector<Vector3>& corners) {
  TriangleMesh out;
  std::map<std::array<double, 3>, int> index;
  const auto vertex = [&](const Vector3& p) {
    const auto [it, added] =
        index.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(out.vertices.size()));
    if (added) out.vertices.push_back(p);
    return it->second;
  };
  for (std::size_t k = 0; k + 2 < corners.size(); k += 3) {
    const std::array<int, 3> t{vertex(corners[k]), vertex(corners[k + 1]), vertex(corners[k + 2])};
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    out.triangles.push_back(t);
  }
  return out;
}

std::vector<TriangleMesh> split_shells(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) {
      const int a = find_root(parent, t[0]), b = find_root(parent, t[k]);
      if (a != b) parent[static_cast<std::size_t>(b)] = a;
    }
  }
  std::vector<TriangleMesh> shells;
  std::unordered_map<int, std::size_t> shell_of_root;
  std::vector<std::unordered_map<int, int>> renumber;
  for (const auto& t : mesh.triangles) {
    const int root = find_root(parent, t[0]);
    const auto [it, added] = shell_of_root.try_emplace(root, shells.size());
    if (added) {
      shells.emplace_back();
      renumber.emplace_back();
    }
    TriangleMesh& shell = shells[it->second];
    std::array<int, 3> local{};
    for (int k = 0; k < 3; ++k) {
      const auto [v, fresh] =
          renumber[it->second].try_emplace(t[k], static_cast<int>(shell.vertices.size()));
      if (fresh) shell.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
      local[k] = v->second;
    }
    shell.triangles.push_back(local);
  }
  return shells;
}

std::optional<std::string> closed_surface_problem(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return "no triangle";
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vector3& p : mesh.vertices) {
    if (!p.allFinite()) return "a vertex coordinate is not finite";
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  const double size = (hi - lo).norm();
  std::size_t flat = 0;
  std::unordered_map<std::uint64_t, int> directed;  // uses of each directed edge
  for (const auto& t : mesh.triangles) {
    const Vector3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vector3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vector3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    // Relative to the part's size: collinear corners written with float precision.
    if (!((b - a).cross(c - a).norm() > 1e-12 * size * size)) ++flat;
    for (int k = 0; k < 3; ++k) ++directed[edge_key(t[k], t[(k + 1) % 3])];
  }
  if (flat > 0) return fmt::format("{} triangles have no area (collinear corners)", flat);
  std::size_t open = 0, shared = 0, flipped = 0;
  for (const auto& [key, uses] : directed) {
    const int from = static_cast<int>(key >> 32), to = static_cast<int>(key & 0xffffffffu);
    const auto back = directed.find(edge_key(to, from));
    const int reverse = back == directed.end() ? 0 : back->second;
    if (uses + reverse > 2) {
      ++shared;
    } else if (uses == 2) {
      ++flipped;
    } else if (reverse == 0) {
      ++open;
    }
  }
  if (open > 0) {
    return fmt::format("an open mesh, not watertight: {} edges belong to one triangle only", open);
  }
  if (shared > 0) {
    return fmt::format("not a closed surface: {} edges are shared by more than two triangles",
                       std::max<std::size_t>(1, shared / 2));
  }
  if (flipped > 0) {
    return fmt::format(
        "its triangles are not consistently oriented: {} edges run the same way "
        "in both of their triangles",
        flipped);
  }
  return std::nullopt;
}

double signed_volume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    six_v += mesh.vertices[static_cast<std::size_t>(t[0])].dot(
        mesh.vertices[static_cast<std::size_t>(t[1])].cross(
            mesh.vertices[static_cast<std::size_t>(t[2])]));
  }
  return six_v / 6.0;
}

void flip(TriangleMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace maintbot::cad::internal
