// The work piece's offset fused from its components' fits, on synthetic correspondences whose
// information is known: a direction the base does not see is taken from the part that does, a
// direction nothing pins stays where the base's fit left it, and a part that moved on its own is
// left out.
#include "maintbot/perception/work_piece_offset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace maintbot::perception {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Information of point-to-plane correspondences: sum of J J^T, J = [n; p x n] about W's origin.
struct Information {
  Matrix6 A = Matrix6::Zero();
  void add(const Vector3& p, const Vector3& n) {
    Vector6 J;
    J.head<3>() = n;
    J.tail<3>() = p.cross(n);
    A.noalias() += J * J.transpose();
  }
  // An nu x nv grid on the face through `centre` spanned by half-extents `u` and `v`.
  void face(const Vector3& centre, const Vector3& u, const Vector3& v, const Vector3& n, int nu,
            int nv) {
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nv; ++j) {
        const double a = -1.0 + 2.0 * (i + 0.5) / nu;
        const double b = -1.0 + 2.0 * (j + 0.5) / nv;
        add(centre + a * u + b * v, n);
      }
    }
  }
};

Pose shifted(const Vector3& t, double yaw = 0.0, const Vector3& about = Vector3::Zero()) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
  X.translation() = about - X.linear() * about + t;
  return X;
}

// The valve's manifold as a 24 x 16 x 4 cm block at c, seen on its top and its +y side only.
Information block_top_and_side(const Vector3& c) {
  Information info;
  info.face(c + Vector3(0, 0, 0.02), Vector3(0.12, 0, 0), Vector3(0, 0.08, 0), Vector3::UnitZ(), 60,
            40);
  info.face(c + Vector3(0, 0.08, 0), Vector3(0.12, 0, 0), Vector3(0, 0, 0.02), Vector3::UnitY(), 60,
            20);
  return info;
}

// A 4 x 4 x 3 cm box at c seen on its top and all four sides.
Information box_all_round(const Vector3& c) {
  Information info;
  info.face(c + Vector3(0, 0, 0.015), Vector3(0.02, 0, 0), Vector3(0, 0.02, 0), Vector3::UnitZ(),
            10, 10);
  for (const Vector3& n :
       {Vector3(1, 0, 0), Vector3(-1, 0, 0), Vector3(0, 1, 0), Vector3(0, -1, 0)}) {
    const Vector3 u = n.cross(Vector3::UnitZ()) * 0.02;
    info.face(c + 0.02 * n, u, Vector3(0, 0, 0.015), n, 10, 8);
  }
  return info;
}

TEST(WorkPieceOffset, ADirectionTheBaseDoesNotSeeComesFromThePartOnIt) {
  const Vector3 c(0.45, 0.0, 0.02);
  // The work piece is off by (1, -2, 0) mm and 1 degree about z; the block's fit slid 10 mm
  // along its length, which its views do not pin.
  const Pose X_true = shifted(Vector3(0.001, -0.002, 0.0), 1.0 * kDeg, c);
  const OffsetEstimate own{shifted(Vector3(0.010, 0.0, 0.0)) * X_true, block_top_and_side(c).A};
  const std::vector<OffsetEstimate> parts{{X_true, box_all_round(c + Vector3(0, 0, 0.04)).A}};
  const Pose X = fuse_offsets(own, parts, c);
  EXPECT_NEAR(translation_distance(X, X_true), 0.0, 1e-6);
  EXPECT_NEAR(rotation_angle(X, X_true), 0.0, 1e-6);
}

TEST(WorkPieceOffset, ADirectionNothingPinsStaysWhereTheBaseFitLeftIt) {
  const Vector3 c(0.45, 0.0, 0.06);
  // A tank and its cap, both cylinders on one axis: their spin is in no correspondence. The
  // two fits put the axis 0.36 mm apart, each fit's information about its own axis, so that
  // the sum has a nearly, not exactly, null direction (a plain solve turned the cell's tank by
  // 7 degrees); the fused turn about z stays the tank's (none).
  // Each seen from one side: its side over the half facing the cameras (-x), its top.
  const auto cylinder = [](const Vector3& centre, double r, double h) {
    Information info;
    for (int i = 0; i < 36; ++i) {
      const double phi = std::numbers::pi * (0.5 + i / 36.0);
      const Vector3 n(std::cos(phi), std::sin(phi), 0.0);
      for (int k = 0; k < 10; ++k) {
        info.add(centre + r * n + Vector3(0, 0, h * (k / 9.0 - 0.5)), n);
      }
      info.add(centre + Vector3(0, 0, h / 2) + 0.5 * r * n, Vector3::UnitZ());
    }
    return info;
  };
  const auto tilted = [&](const Vector3& t, double angle, const Vector3& axis) {
    Pose X = shifted(t);
    X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    X.translation() = c - X.linear() * c + t;
    return X;
  };
  // The cell's fits of seed 2001: shifts and small tilts about nearly the same axis.
  const Pose X_tank = tilted(Vector3(0.0014, 0.0025, 0.0007), 0.107 * kDeg, Vector3(0.30, 0.95, 0));
  const Pose X_cap = tilted(Vector3(0.0020, 0.0023, 0.0002), 0.034 * kDeg, Vector3(0.28, 0.96, 0));
  const OffsetEstimate own{X_tank, cylinder(X_tank * c, 0.12, 0.12).A};
  const std::vector<OffsetEstimate> parts{
      {X_cap, cylinder(X_cap * (c + Vector3(0, 0, 0.075)), 0.035, 0.03).A}};
  const Pose X = fuse_offsets(own, parts, c);
  const Eigen::AngleAxisd turn(X_tank.linear().transpose() * X.linear());
  EXPECT_LT(std::abs(turn.angle() * turn.axis().z()), 0.01 * kDeg);
  // The tank's centre ends nearer its own fit than the two fits are apart (the fit of both
  // together; the two disagree by 0.36 mm, which a small tilt of the pair takes up).
  EXPECT_LT((X * c - X_tank * c).norm(), (X_cap * c - X_tank * c).norm());
}

TEST(WorkPieceOffset, APartAwayFromTheBaseWhereTheBaseSeesWellIsLeftOut) {
  const Vector3 c(0.45, 0.0, 0.02);
  const Pose X_own = shifted(Vector3(0.001, -0.002, 0.0));
  const OffsetEstimate own{X_own, block_top_and_side(c).A};
  // A valve pushed 3 mm along y on its block (within the 8 mm of a displacement): the block's
  // side pins y, so the valve's x says nothing either.
  for (const double dy : {0.003, -0.0025}) {
    const std::vector<OffsetEstimate> parts{
        {shifted(Vector3(0.004, dy, 0.0)) * X_own, box_all_round(c + Vector3(0, 0, 0.04)).A}};
    const Pose X = fuse_offsets(own, parts, c);
    EXPECT_NEAR(translation_distance(X, X_own), 0.0, 1e-9) << dy;
  }
  // The same valve 0.5 mm off along y is a fit's noise: it gives x.
  const std::vector<OffsetEstimate> parts{
      {shifted(Vector3(0.004, 0.0005, 0.0)) * X_own, box_all_round(c + Vector3(0, 0, 0.04)).A}};
  const Pose X = fuse_offsets(own, parts, c);
  EXPECT_NEAR(X.translation().x() - X_own.translation().x(), 0.004, 1e-4);
}

}  // namespace
}  // namespace maintbot::perception
