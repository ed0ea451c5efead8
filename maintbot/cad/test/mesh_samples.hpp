// Triangle meshes the mesh import tests write themselves (mm, counter-clockwise seen from outside):
// boxes with every face cut into k × k squares, cylinders and square blocks with a bore as
// regular polygons of n sides, written as ASCII STL, OBJ or glTF (metres, +Y up; .gltf with a
// .bin buffer, or .glb).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::cad::test {

struct Mesh {
  std::string name;
  std::vector<Vector3> v;
  std::vector<std::array<int, 3>> t;

  int add(const Vector3& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
  // Two triangles a b c, a c d of a quad counter-clockwise from outside.
  void quad(int a, int b, int c, int d) {
    t.push_back({a, b, c});
    t.push_back({a, c, d});
  }
};

// An axis-aligned box from lo to hi, each face a k × k grid of squares (shared grid vertices).
inline Mesh box(const std::string& name, const Vector3& lo, const Vector3& hi, int k) {
  Mesh m{name, {}, {}};
  // Each face: origin corner, two edge vectors u, v with u × v outward.
  const Vector3 s = hi - lo;
  const Vector3 X(s.x(), 0, 0), Y(0, s.y(), 0), Z(0, 0, s.z());
  const std::array<std::array<Vector3, 3>, 6> faces{
      {{lo, Y, X}, {lo + Z, X, Y}, {lo, X, Z}, {lo + Y, Z, X}, {lo, Z, Y}, {lo + X, Y, Z}}};
  // Grid vertices are shared within a face; faces meet along edges whose vertices are written
  // with the same digits, so the import's weld joins them.
  for (const auto& [o, u, w] : faces) {
    std::vector<int> id;
    for (int i = 0; i <= k; ++i) {
      for (int j = 0; j <= k; ++j)
        id.push_back(m.add(o + u * (double(i) / k) + w * (double(j) / k)));
    }
    const auto at = [&](int i, int j) { return id[static_cast<std::size_t>(i * (k + 1) + j)]; };
    for (int i = 0; i < k; ++i) {
      for (int j = 0; j < k; ++j) m.quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return m;
}

// A cylinder on the z axis through (cx, cy): radius r, z from z0 to z1, n sides, `rings` bands
// along the axis, caps as fans around their centres.
inline Mesh cylinder(const std::string& name, double cx, double cy, double r, double z0, double z1,
                     int n, int rings) {
  Mesh m{name, {}, {}};
  std::vector<std::vector<int>> ring(static_cast<std::size_t>(rings) + 1);
  for (int j = 0; j <= rings; ++j) {
    const double z = z0 + (z1 - z0) * j / rings;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      ring[static_cast<std::size_t>(j)].push_back(
          m.add({cx + r * std::cos(a), cy + r * std::sin(a), z}));
    }
  }
  const auto at = [&](int j, int i) {
    return ring[static_cast<std::size_t>(j)][static_cast<std::size_t>((i + n) % n)];
  };
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < n; ++i) m.quad(at(j, i), at(j, i + 1), at(j + 1, i + 1), at(j + 1, i));
  }
  const int bottom = m.add({cx, cy, z0}), top = m.add({cx, cy, z1});
  for (int i = 0; i < n; ++i) {
    m.t.push_back({bottom, at(0, i + 1), at(0, i)});
    m.t.push_back({top, at(rings, i), at(rings, i + 1)});
  }
  return m;
}

// A solid of revolution about the z axis through (0, 0): the profile (r, z) runs from a point on
// the axis up the outside to another point on the axis, its inner points become rings of n vertices
// and the two ends fans; a shaft with a head is {(0, z0), (r, z0), (r, z1), (R, z1), (R, z2), (0,
// z2)}.
inline Mesh revolved(const std::string& name, const std::vector<std::pair<double, double>>& profile,
                     int n) {
  Mesh m{name, {}, {}};
  const int rings = static_cast<int>(profile.size()) - 2;
  std::vector<std::vector<int>> ring(static_cast<std::size_t>(rings));
  for (int k = 0; k < rings; ++k) {
    const auto [r, z] = profile[static_cast<std::size_t>(k) + 1];
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      ring[static_cast<std::size_t>(k)].push_back(m.add({r * std::cos(a), r * std::sin(a), z}));
    }
  }
  const auto at = [&](int k, int i) {
    return ring[static_cast<std::size_t>(k)][static_cast<std::size_t>((i + n) % n)];
  };
  for (int k = 0; k + 1 < rings; ++k) {
    for (int i = 0; i < n; ++i) m.quad(at(k, i), at(k, i + 1), at(k + 1, i + 1), at(k + 1, i));
  }
  const int bottom = m.add({0, 0, profile.front().second});
  const int top = m.add({0, 0, profile.back().second});
  for (int i = 0; i < n; ++i) {
    m.t.push_back({bottom, at(0, i + 1), at(0, i)});
    m.t.push_back({top, at(rings - 1, i), at(rings - 1, i + 1)});
  }
  return m;
}

// A square block (side `side`, centred on the z axis, z from 0 to h) with a through bore of
// radius r on the z axis, n sides (n a multiple of 4: the rays at 45° meet the block's corners).
inline Mesh bored_block(const std::string& name, double side, double h, double r, int n) {
  Mesh m{name, {}, {}};
  std::array<std::vector<int>, 2> inner, outer;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n + std::numbers::pi / 4;
      const double c = std::cos(a), s = std::sin(a);
      const double to_square = 0.5 * side / std::max(std::abs(c), std::abs(s));
      inner[static_cast<std::size_t>(j)].push_back(m.add({r * c, r * s, j * h}));
      outer[static_cast<std::size_t>(j)].push_back(m.add({to_square * c, to_square * s, j * h}));
    }
  }
  const auto I = [&](int j, int i) { return inner[j][static_cast<std::size_t>((i + n) % n)]; };
  const auto O = [&](int j, int i) { return outer[j][static_cast<std::size_t>((i + n) % n)]; };
  for (int i = 0; i < n; ++i) {
    m.quad(I(1, i), O(1, i), O(1, i + 1), I(1, i + 1));  // top, +z
    m.quad(I(0, i), I(0, i + 1), O(0, i + 1), O(0, i));  // bottom, -z
    m.quad(O(0, i), O(0, i + 1), O(1, i + 1), O(1, i));  // outer walls
    m.quad(I(0, i), I(1, i), I(1, i + 1), I(0, i + 1));  // the bore's wall, facing the axis
  }
  return m;
}

inline void write_stl(const std::filesystem::path& file, const std::vector<Mesh>& meshes) {
  std::ofstream out(file);
  out.precision(10);
  for (const Mesh& m : meshes) {
    out << "solid " << m.name << "\n";
    for (const auto& t : m.t) {
      const Vector3 n = (m.v[t[1]] - m.v[t[0]]).cross(m.v[t[2]] - m.v[t[0]]).normalized();
      out << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
      for (const int i : t)
        out << "   vertex " << m.v[i].x() << " " << m.v[i].y() << " " << m.v[i].z() << "\n";
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid " << m.name << "\n";
  }
}

inline void write_obj(const std::filesystem::path& file, const std::vector<Mesh>& meshes) {
  std::ofstream out(file);
  out.precision(10);
  int base = 1;
  for (const Mesh& m : meshes) {
    out << "o " << m.name << "\n";
    for (const Vector3& p : m.v) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const auto& t : m.t) {
      out << "f " << t[0] + base << " " << t[1] + base << " " << t[2] + base << "\n";
    }
    base += static_cast<int>(m.v.size());
  }
}

// glTF 2.0: one node and mesh per part, float positions in metres with +Y up (the model's z is
// glTF's y), uint32 indices, all in one buffer: the JSON (its buffer's uri left to the caller) and
// the buffer's bytes.
inline std::pair<nlohmann::json, std::vector<char>> gltf_of(const std::vector<Mesh>& meshes) {
  std::vector<char> bin;
  const auto put = [&](const void* data, std::size_t size) {
    const char* c = static_cast<const char*>(data);
    bin.insert(bin.end(), c, c + size);
  };
  nlohmann::json nodes = nlohmann::json::array(), gl_meshes = nlohmann::json::array();
  nlohmann::json accessors = nlohmann::json::array(), views = nlohmann::json::array();
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (const Mesh& m : meshes) {
    std::array<float, 3> lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
    const std::size_t vertex_offset = bin.size();
    for (const Vector3& p : m.v) {
      const std::array<float, 3> q{float(p.x() * 1e-3), float(p.z() * 1e-3), float(-p.y() * 1e-3)};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
      put(q.data(), sizeof q);
    }
    const std::size_t index_offset = bin.size();
    for (const auto& t : m.t) {
      for (const int i : t) {
        const auto u = static_cast<std::uint32_t>(i);
        put(&u, sizeof u);
      }
    }
    const int view = static_cast<int>(views.size());
    views.push_back({{"buffer", 0},
                     {"byteOffset", vertex_offset},
                     {"byteLength", index_offset - vertex_offset}});
    views.push_back(
        {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", bin.size() - index_offset}});
    const int accessor = static_cast<int>(accessors.size());
    accessors.push_back({{"bufferView", view},
                         {"componentType", 5126},
                         {"count", m.v.size()},
                         {"type", "VEC3"},
                         {"min", lo},
                         {"max", hi}});
    accessors.push_back({{"bufferView", view + 1},
                         {"componentType", 5125},
                         {"count", 3 * m.t.size()},
                         {"type", "SCALAR"}});
    scene_nodes.push_back(nodes.size());
    nodes.push_back({{"name", m.name}, {"mesh", gl_meshes.size()}});
    gl_meshes.push_back(
        {{"name", m.name},
         {"primitives",
          {{{"attributes", {{"POSITION", accessor}}}, {"indices", accessor + 1}, {"mode", 4}}}}});
  }
  const nlohmann::json gltf{{"asset", {{"version", "2.0"}}},
                            {"scene", 0},
                            {"scenes", {{{"nodes", scene_nodes}}}},
                            {"nodes", nodes},
                            {"meshes", gl_meshes},
                            {"accessors", accessors},
                            {"bufferViews", views},
                            {"buffers", {{{"byteLength", bin.size()}}}}};
  return {gltf, bin};
}

// .gltf with the buffer in a .bin beside it.
inline void write_gltf(const std::filesystem::path& file, const std::vector<Mesh>& meshes) {
  auto [gltf, bin] = gltf_of(meshes);
  const std::filesystem::path bin_file = std::filesystem::path(file).replace_extension(".bin");
  std::ofstream(bin_file, std::ios::binary)
      .write(bin.data(), static_cast<std::streamsize>(bin.size()));
  gltf["buffers"][0]["uri"] = bin_file.filename().string();
  std::ofstream(file) << gltf.dump(1);
}

// .glb: the header, the JSON chunk and the BIN chunk, each padded to 4 bytes.
inline void write_glb(const std::filesystem::path& file, const std::vector<Mesh>& meshes) {
  auto [gltf, bin] = gltf_of(meshes);
  std::string json = gltf.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  std::ofstream out(file, std::ios::binary);
  const auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67), u32(2), u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size())), u32(0x4E4F534A);  // "JSON"
  out.write(json.data(), static_cast<std::streamsize>(json.size()));
  u32(static_cast<std::uint32_t>(bin.size())), u32(0x004E4942);  // "BIN\0"
  out.write(bin.data(), static_cast<std::streamsize>(bin.size()));
}

}  // namespace maintbot::cad::test
