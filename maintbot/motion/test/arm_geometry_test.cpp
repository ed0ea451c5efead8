#include "maintbot/motion/arm_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace maintbot::motion {
namespace {

Pose placed(double z, double tilt_about_x) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(0.3, -0.2, z);
  X.linear() = Eigen::AngleAxisd(tilt_about_x, Vector3::UnitX()).toRotationMatrix();
  return X;
}

// The lowest point of each kind, from its closed form: a cylinder's axis end less r sin(tilt), a
// capsule's cap sphere, a box's extent along z.
TEST(LowestPointZ, MatchesTheClosedFormOfEachShapeAtAnyTilt) {
  LinkShape cylinder;
  cylinder.kind = ShapeKind::kCylinder;
  cylinder.radius = 0.05;
  cylinder.length = 0.4;
  LinkShape capsule = cylinder;
  capsule.kind = ShapeKind::kCapsule;
  LinkShape box;
  box.kind = ShapeKind::kBox;
  box.box_size = Vector3(0.1, 0.2, 0.3);
  for (const double tilt : {0.0, 0.3, std::numbers::pi / 4, std::numbers::pi / 2, 2.5}) {
    const double c = std::abs(std::cos(tilt)), s = std::abs(std::sin(tilt));
    EXPECT_NEAR(lowest_point_z(cylinder, placed(1.0, tilt)), 1.0 - 0.2 * c - 0.05 * s, 1e-12);
    EXPECT_NEAR(lowest_point_z(capsule, placed(1.0, tilt)), 1.0 - 0.2 * c - 0.05, 1e-12);
    // Turned about x: y and z of the box mix, x stays horizontal.
    EXPECT_NEAR(lowest_point_z(box, placed(1.0, tilt)), 1.0 - 0.1 * s - 0.15 * c, 1e-12);
  }
}

}  // namespace
}  // namespace maintbot::motion
