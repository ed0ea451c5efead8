// The mesh checks below the import (detail/triangle_mesh.hpp): welding, shells, what makes a mesh
// no closed surface, and the cylinder fit's acceptance, on meshes built here.
#include "maintbot/cad/detail/triangle_mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "mesh_samples.hpp"

namespace maintbot::cad::internal {
namespace {

using ::testing::HasSubstr;

std::vector<Vector3> corners_of(const test::Mesh& m) {
  std::vector<Vector3> out;
  for (const auto& t : m.t) {
    for (const int i : t) out.push_back(m.v[static_cast<std::size_t>(i)]);
  }
  return out;
}

TriangleMesh welded(const test::Mesh& m) { return weld(corners_of(m)); }

// A 2 × 2-cut box: 6 faces × 9 grid points, less the 12 edges' and 8 corners' repeats, is the
// 26 vertices of a 3 × 3 × 3 lattice's surface; 48 triangles; volume 10³.
TEST(CadTriangleMesh, WeldJoinsEqualCornersAndTheBoxIsClosed) {
  const TriangleMesh m = welded(test::box("b", {0, 0, 0}, {10, 10, 10}, 2));
  EXPECT_EQ(m.vertices.size(), 26u);
  EXPECT_EQ(m.triangles.size(), 48u);
  EXPECT_EQ(closed_surface_problem(m), std::nullopt);
  EXPECT_NEAR(signed_volume(m), 1000.0, 1e-9);
  TriangleMesh inward = m;
  flip(inward);
  EXPECT_NEAR(signed_volume(inward), -1000.0, 1e-9);
}

TEST(CadTriangleMesh, ShellsSplitWhereNoVertexIsShared) {
  test::Mesh two = test::box("a", {0, 0, 0}, {1, 1, 1}, 1);
  const test::Mesh b = test::box("b", {5, 0, 0}, {6, 1, 1}, 3);
  const int base = static_cast<int>(two.v.size());
  two.v.insert(two.v.end(), b.v.begin(), b.v.end());
  for (auto t : b.t) two.t.push_back({t[0] + base, t[1] + base, t[2] + base});
  const std::vector<TriangleMesh> shells = split_shells(welded(two));
  ASSERT_EQ(shells.size(), 2u);
  EXPECT_EQ(shells[0].triangles.size(), 12u);
  EXPECT_EQ(shells[1].triangles.size(), 108u);
  for (const TriangleMesh& s : shells) EXPECT_EQ(closed_surface_problem(s), std::nullopt);
}

TEST(CadTriangleMesh, WhatIsNoClosedSurface) {
  test::Mesh open = test::box("b", {0, 0, 0}, {1, 1, 1}, 1);
  open.t.pop_back();
  EXPECT_THAT(*closed_surface_problem(welded(open)),
              HasSubstr("open mesh, not watertight: 3 edges belong to one triangle only"));

  // A fin: one more triangle on an edge of the closed box.
  test::Mesh fin = test::box("b", {0, 0, 0}, {1, 1, 1}, 1);
  const int tip = fin.add({0.5, 0.5, 3});
  fin.t.push_back({fin.t[0][0], fin.t[0][1], tip});
  fin.t.push_back({fin.t[0][1], fin.t[0][0], tip});
  EXPECT_THAT(*closed_surface_problem(welded(fin)), HasSubstr("shared by more than two"));

  test::Mesh flipped = test::box("b", {0, 0, 0}, {1, 1, 1}, 1);
  std::swap(flipped.t[3][1], flipped.t[3][2]);
  EXPECT_THAT(*closed_surface_problem(welded(flipped)), HasSubstr("not consistently oriented"));

  TriangleMesh flat = welded(test::box("b", {0, 0, 0}, {1, 1, 1}, 1));
  flat.vertices.push_back({2, 0, 0}), flat.vertices.push_back({3, 0, 0});
  flat.vertices.push_back({4, 0, 0});
  flat.triangles.push_back({8, 9, 10});
  EXPECT_THAT(*closed_surface_problem(flat), HasSubstr("1 triangles have no area"));

  TriangleMesh nan = welded(test::box("b", {0, 0, 0}, {1, 1, 1}, 1));
  nan.vertices[0].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(*closed_surface_problem(nan), HasSubstr("not finite"));
}

// A 32-gon shaft, r 5: one cylinder, its vertex circle, axis z, 20 mm, convex, a full turn; the
// same as a bore (the mesh turned inside out) is concave.
TEST(CadTriangleMesh, CylinderFitOnAPolygonalShaft) {
  const TriangleMesh m = welded(test::cylinder("s", 1, 2, 5, 0, 20, 32, 3));
  const std::vector<MeshCylinder> c = fit_mesh_cylinders(m, 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].radius, 5.0, 1e-9);
  EXPECT_NEAR(std::abs(c[0].direction.z()), 1.0, 1e-12);
  EXPECT_NEAR((c[0].point - Vector3(1, 2, c[0].point.z())).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c[0].t_max - c[0].t_min, 20.0, 1e-9);
  EXPECT_TRUE(c[0].convex);
  EXPECT_DOUBLE_EQ(c[0].coverage, 1.0);
  EXPECT_NEAR(c[0].facet_angle, 2 * std::numbers::pi / 32, 1e-9);
  EXPECT_EQ(c[0].triangles.size(), 2u * 32 * 3);
  // Half the sagitta of a 32-gon of radius 5: 5 (1 − cos(π/32)) / 2.
  EXPECT_NEAR(c[0].tolerance, 2.5 * (1 - std::cos(std::numbers::pi / 32)), 1e-12);

  TriangleMesh bore = m;
  flip(bore);
  const std::vector<MeshCylinder> b = fit_mesh_cylinders(bore, 0.5);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_FALSE(b[0].convex);
}

}  // namespace
}  // namespace maintbot::cad::internal
