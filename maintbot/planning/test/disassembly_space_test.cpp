// Disassembly spaces per contact type against their analytic sets, eq. (1)'s intersection
// properties, rotational freedom and the sdof classes built from them.
#include "maintbot/planning/disassembly_space.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/sphere.hpp"

namespace maintbot::planning {
namespace {

constexpr std::size_t kN = 4096;
const double kSinEps = std::sin(model::kModelAngleTolerance);

ContactConstraint plane(const Vector3& m) {
  ContactConstraint c;
  c.type = model::ContactType::kPlanar;
  c.kind = ConstraintKind::kHalfSpace;
  c.direction_W = m.normalized();
  return c;
}

ContactConstraint axis(const Vector3& a, model::ContactType type,
                       const Vector3& p = Vector3::Zero()) {
  ContactConstraint c;
  c.type = type;
  c.kind = ConstraintKind::kAxis;
  c.direction_W = a.normalized();
  c.point_W = p;
  return c;
}

SphereSamples sphere_with(std::vector<Vector3> directions) {
  std::vector<Vector3> both;
  for (const Vector3& d : directions)
    both.push_back(d.normalized()), both.push_back(-d.normalized());
  return SphereSamples(kN, both);
}

std::size_t lattice_count(const SphereSamples& s, const DirectionSet& w) {
  return static_cast<std::size_t>(
      std::count_if(w.begin(), w.end(), [&](std::uint32_t i) { return i < s.lattice_size(); }));
}

// Plane about z: z_i > sin ε ⇔ i < n(1 − sin ε)/2 − 1/2, i.e. 2012 lattice samples for ε = 1°
// (n/2 = 2048 less the 1° band), plus the exact +z extra.
TEST(DisassemblySpace, PlaneContactKeepsTheOpenHemisphereOnTheNormalsSide) {
  const SphereSamples s = sphere_with({Vector3::UnitZ()});
  DisassemblySpaceQuery q(s);
  DirectionSet w;
  q.constraint_space(plane(Vector3::UnitZ()), w);
  const double analytic = kN * (1.0 - kSinEps) / 2.0;
  EXPECT_EQ(lattice_count(s, w), static_cast<std::size_t>(std::ceil(analytic - 0.5)));
  EXPECT_EQ(w.size(), lattice_count(s, w) + 1);  // +z, not −z
  EXPECT_TRUE(std::binary_search(w.begin(), w.end(), s.find_extra(Vector3::UnitZ())));
  EXPECT_FALSE(std::binary_search(w.begin(), w.end(), s.find_extra(-Vector3::UnitZ())));
  EXPECT_TRUE(std::is_sorted(w.begin(), w.end()));
  for (std::size_t i = 0; i < s.size(); ++i) {  // exactly the analytic set
    EXPECT_EQ(std::binary_search(w.begin(), w.end(), i), s.direction(i).z() > kSinEps) << i;
  }
}

// Tilted, the count is the cap share again within the lattice's discrepancy (1% of n/2).
TEST(DisassemblySpace, TiltedPlaneKeepsAboutHalfTheSphere) {
  const Vector3 m = Vector3(1, 1, 1).normalized();
  const SphereSamples s = sphere_with({m});
  DisassemblySpaceQuery q(s);
  DirectionSet w;
  q.constraint_space(plane(m), w);
  EXPECT_NEAR(static_cast<double>(lattice_count(s, w)), kN * (1.0 - kSinEps) / 2.0, 20.0);
}

// A concentric axis keeps ± the axis: the two exact extras, and lattice samples only within ε
// (the lattice's nearest sample to a pole is acos(1 − 1/n) = 1.27° away, so none for z).
TEST(DisassemblySpace, ConcentricContactKeepsBothEndsOfTheAxis) {
  const SphereSamples s = sphere_with({Vector3::UnitZ()});
  DisassemblySpaceQuery q(s);
  DirectionSet w;
  q.constraint_space(axis(Vector3::UnitZ(), model::ContactType::kConcentric), w);
  const DirectionSet expected = [&] {
    DirectionSet e{static_cast<std::uint32_t>(s.find_extra(Vector3::UnitZ())),
                   static_cast<std::uint32_t>(s.find_extra(-Vector3::UnitZ()))};
    std::sort(e.begin(), e.end());
    return e;
  }();
  EXPECT_EQ(w, expected);

  const Vector3 a = Vector3(1, 2, 3).normalized();
  const SphereSamples t = sphere_with({a});
  DisassemblySpaceQuery qt(t);
  qt.constraint_space(axis(a, model::ContactType::kScrewed), w);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(std::binary_search(w.begin(), w.end(), i),
              std::abs(t.direction(i).dot(a)) >= std::cos(model::kModelAngleTolerance))
        << i;
  }
  EXPECT_GE(w.size(), 2u);
}

TEST(DisassemblySpace, PointContactIsTheSameHalfSpaceAsAPlane) {
  const Vector3 m = Vector3(0, 1, 1).normalized();
  const SphereSamples s = sphere_with({m});
  DisassemblySpaceQuery q(s);
  ContactConstraint point = plane(m);
  point.type = model::ContactType::kPoint;
  DirectionSet a, b;
  q.constraint_space(point, a);
  q.constraint_space(plane(m), b);
  EXPECT_EQ(a, b);
}

DirectionSet random_set(std::mt19937& rng, std::size_t universe, double p) {
  std::bernoulli_distribution keep(p);
  DirectionSet s;
  for (std::uint32_t i = 0; i < universe; ++i) {
    if (keep(rng)) s.push_back(i);
  }
  return s;
}

// Sort-and-compare against std::set_intersection, over dense/dense and sparse/dense pairs (the
// merge and the galloping paths), with the algebra of eq. (1).
TEST(Intersection, MatchesTheSetAlgebra) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const double pa = trial % 2 ? 0.5 : 0.002, pb = 0.3 + 0.001 * trial;
    const DirectionSet a = random_set(rng, 5000, pa), b = random_set(rng, 5000, pb);
    DirectionSet expected;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(expected));
    EXPECT_EQ(intersect(a, b), expected);
    EXPECT_EQ(intersect(b, a), expected);  // commutative
    EXPECT_EQ(intersect(a, a), a);         // idempotent
    const DirectionSet c = random_set(rng, 5000, 0.4);
    EXPECT_EQ(intersect(intersect(a, b), c), intersect(a, intersect(b, c)));  // associative
    EXPECT_EQ(intersect(a, DirectionSet{}), DirectionSet{});
  }
}

TEST(Intersection, OpposingPlanesLeaveNothing) {
  const SphereSamples s = sphere_with({Vector3::UnitZ(), Vector3(1, 1, 0)});
  DisassemblySpaceQuery q(s);
  for (const Vector3& m : {Vector3(Vector3::UnitZ()), Vector3(Vector3(1, 1, 0).normalized())}) {
    DirectionSet up, down;
    q.constraint_space(plane(m), up);
    q.constraint_space(plane(-m), down);
    EXPECT_TRUE(intersect(up, down).empty());
    const std::vector<ContactConstraint> both{plane(m), plane(-m)};
    EXPECT_EQ(q.compute(both).sdof, Sdof::kFix);
  }
}

// Two perpendicular planes leave a quarter of the sphere less two bands: fits, not agpp.
TEST(Sdof, ClassesFromConstraintSets) {
  const SphereSamples s = sphere_with({Vector3::UnitZ(), Vector3::UnitX()});
  DisassemblySpaceQuery q(s);
  const auto sdof = [&](std::vector<ContactConstraint> c) { return q.compute(c).sdof; };
  EXPECT_EQ(sdof({}), Sdof::kFree);
  EXPECT_EQ(q.compute({}).directions.size(), s.size());
  EXPECT_EQ(sdof({plane(Vector3::UnitZ())}), Sdof::kAgpp);
  EXPECT_EQ(sdof({plane(Vector3::UnitZ()), plane(Vector3::UnitZ())}), Sdof::kAgpp);
  const std::vector<ContactConstraint> corner{plane(Vector3::UnitZ()), plane(Vector3::UnitX())};
  const DisassemblySpace quarter = q.compute(corner);
  EXPECT_EQ(quarter.sdof, Sdof::kFits);
  EXPECT_NEAR(static_cast<double>(lattice_count(s, quarter.directions)),
              kN / 4.0 * (1 - kSinEps) * (1 - kSinEps), 25.0);
  // The chosen direction is the corner's bisector, (1, 0, 1)/√2, to within a lattice spacing.
  EXPECT_GT(quarter.chosen_W.dot(Vector3(1, 0, 1).normalized()), std::cos(s.spacing()));

  using model::ContactType;
  const std::vector<ContactConstraint> peg{axis(Vector3::UnitZ(), ContactType::kConcentric),
                                           plane(Vector3::UnitZ())};
  const DisassemblySpace lin = q.compute(peg);
  EXPECT_EQ(lin.sdof, Sdof::kLin);
  EXPECT_EQ(lin.directions.size(), 1u);
  EXPECT_EQ(lin.chosen_W, Vector3::UnitZ());
  ASSERT_TRUE(lin.rotation);
  EXPECT_FALSE(lin.rotation->helical);

  const std::vector<ContactConstraint> screw{axis(Vector3::UnitZ(), ContactType::kScrewed),
                                             plane(Vector3::UnitZ()),
                                             axis(Vector3::UnitZ(), ContactType::kConcentric)};
  const DisassemblySpace rot = q.compute(screw);
  EXPECT_EQ(rot.sdof, Sdof::kRot);
  ASSERT_TRUE(rot.rotation);
  EXPECT_TRUE(rot.rotation->helical);

  // A thread whose turn a second, parallel but offset axis prevents: it holds.
  const std::vector<ContactConstraint> pinned{
      axis(Vector3::UnitZ(), ContactType::kScrewed),
      axis(Vector3::UnitZ(), ContactType::kConcentric, Vector3(0.03, 0, 0))};
  EXPECT_EQ(sdof(pinned), Sdof::kFix);
  // A plane not square to the thread axis blocks the turn too.
  EXPECT_EQ(sdof({axis(Vector3::UnitX(), ContactType::kScrewed), plane(Vector3::UnitZ())}),
            Sdof::kFix);
}

TEST(Sdof, AxisOpenAtBothEndsLeavesUpwards) {
  const SphereSamples s = sphere_with({Vector3(0, 1, 1)});
  DisassemblySpaceQuery q(s);
  const std::vector<ContactConstraint> c{axis(Vector3(0, -1, -1), model::ContactType::kConcentric)};
  const DisassemblySpace w = q.compute(c);
  EXPECT_EQ(w.sdof, Sdof::kLin);
  EXPECT_EQ(w.directions.size(), 2u);
  EXPECT_NEAR(w.chosen_W.z(), std::sqrt(0.5), 1e-12);
}

TEST(Extent, BoxAndCylinderAlongAxes) {
  model::Component box;
  box.shape.type = model::ShapeType::kBox;
  box.shape.box_size = Vector3(0.2, 0.1, 0.04);
  const Pose X(Eigen::Translation3d(1, 2, 3));
  EXPECT_NEAR(extent_along(box, X, Vector3::UnitZ()).first, 2.98, 1e-12);
  EXPECT_NEAR(extent_along(box, X, Vector3::UnitZ()).second, 3.02, 1e-12);
  EXPECT_NEAR(extent_along(box, X, Vector3::UnitX()).second, 1.1, 1e-12);
  model::Component cyl;
  cyl.shape.type = model::ShapeType::kCylinder;
  cyl.shape.radius = 0.01;
  cyl.shape.length = 0.08;
  EXPECT_NEAR(extent_along(cyl, X, -Vector3::UnitZ()).first, -3.04, 1e-12);
  EXPECT_NEAR(extent_along(cyl, X, Vector3::UnitY()).second, 2.01, 1e-12);
}

}  // namespace
}  // namespace maintbot::planning
