#include "maintbot/core/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "maintbot/core/error.hpp"
#include "maintbot/core/units.hpp"

namespace maintbot {
namespace {

TEST(Pose, RpyRoundTripOnSeededRandomAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::uniform_real_distribution<double> pitch(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Vector3 rpy(angle(rng), pitch(rng), angle(rng));
    const Pose X = pose_from_xyz_rpy(Vector3(1, 2, 3), rpy);
    const Vector3 back = rpy_from_rotation(X.linear());
    EXPECT_TRUE(pose_from_xyz_rpy(Vector3(1, 2, 3), back).isApprox(X, 1e-12));
  }
}

TEST(Pose, YawOf90DegreesMapsXToY) {
  const Pose X = pose_from_xyz_rpy(Vector3::Zero(), Vector3(0, 0, deg_to_rad(90)));
  EXPECT_NEAR((X.linear() * Vector3::UnitX() - Vector3::UnitY()).norm(), 0.0, 1e-15);
}

TEST(Pose, PoseErrorIsZeroAtGoalAndPointsToIt) {
  const Pose X_WA = pose_from_xyz_rpy(Vector3(0.1, 0.2, 0.3), Vector3(0.1, 0.2, 0.3));
  EXPECT_LT(pose_error(X_WA, X_WA).norm(), 1e-12);
  Pose X_WG = X_WA;
  X_WG.translation() += Vector3(0.01, 0, 0);
  X_WG.linear() = Eigen::AngleAxisd(0.2, Vector3::UnitZ()).toRotationMatrix() * X_WA.linear();
  const Vector6 e = pose_error(X_WA, X_WG);
  EXPECT_NEAR(e(0), 0.01, 1e-12);
  EXPECT_NEAR(e(5), 0.2, 1e-12);  // rotation about world z by 0.2 rad
  EXPECT_NEAR(rotation_angle(X_WA, X_WG), 0.2, 1e-12);
  EXPECT_NEAR(translation_distance(X_WA, X_WG), 0.01, 1e-12);
}

TEST(Pose, TwistAdjointMatchesRigidBodyVelocity) {
  // A body rotating about B's z-axis with w = 1 rad/s; B sits at p_AB = (1, 0, 0).
  // The point at A's origin (fixed to the body) moves with v = w x (p_A - p_B) = (0, -1, 0).
  Pose X_AB = Pose::Identity();
  X_AB.translation() = Vector3(1, 0, 0);
  Twist V_B = Twist::Zero();
  V_B(5) = 1.0;
  const Twist V_A = twist_adjoint(X_AB) * V_B;
  EXPECT_NEAR(V_A(1), -1.0, 1e-15);
  EXPECT_NEAR(V_A(5), 1.0, 1e-15);
}

TEST(Pose, AnyOrthogonalIsUnitAndOrthogonal) {
  for (const Vector3& v : {Vector3(1, 0, 0), Vector3(0, 0, 2), Vector3(0.3, -0.4, 5)}) {
    const Vector3 o = any_orthogonal(v);
    EXPECT_NEAR(o.norm(), 1.0, 1e-12);
    EXPECT_NEAR(o.dot(v), 0.0, 1e-12);
  }
}

TEST(Error, MessageCarriesFileLineAndColumn) {
  const InputError e({"a.yaml", 3, 7}, "unknown key 'foo'", "foo");
  EXPECT_STREQ(e.what(), "a.yaml:3:7: unknown key 'foo'");
  EXPECT_EQ(e.subject(), "foo");
  EXPECT_EQ(SourceLocation({"a.yaml", 0, 0}).to_string(), "a.yaml");
}

}  // namespace
}  // namespace maintbot

namespace maintbot {
namespace {

TEST(Pose, TranslatedAndRotatedAboutOwnZ) {
  const Pose X = pose_from_xyz_rpy(Vector3(0.1, 0.2, 0.3), Vector3(M_PI, 0, 0));  // z points down
  const Pose T = translated(X, Vector3(0, 0, 0.05));
  EXPECT_NEAR(T.translation().z(), 0.35, 1e-15);
  EXPECT_TRUE(T.linear().isApprox(X.linear()));
  const Pose R = rotated_about_own_z(X, 0.3);
  EXPECT_TRUE(R.translation().isApprox(X.translation()));
  EXPECT_NEAR(rotation_angle(X, R), 0.3, 1e-12);
  // The own z-axis (here world -z) is unchanged by a turn about it.
  EXPECT_NEAR((R.linear().col(2) - X.linear().col(2)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace maintbot
