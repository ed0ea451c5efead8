#include "maintbot/core/redundancy.hpp"

#include <gtest/gtest.h>

namespace maintbot {
namespace {

TEST(PostureMotion, VanishesAtTheMiddleOfTheRangesAndPullsTowardsIt) {
  const Eigen::Vector3d lower(-2.0, -1.0, -3.0), upper(2.0, 1.0, -1.0);
  const Eigen::VectorXd middle = 0.5 * (lower + upper);
  Eigen::VectorXd dq0(3);
  posture_motion(lower, upper, Eigen::VectorXd(), middle, PostureGains{}, dq0);
  EXPECT_LT(dq0.norm(), 1e-15);  // the posture term is zero and H's gradient too

  // Without the limit term: k_p W (q_p - q), W = 1 / half range^2, 1 for the narrowest joint.
  const Eigen::Vector3d q = middle + Eigen::Vector3d(0.5, 0.5, -0.5);
  posture_motion(lower, upper, Eigen::VectorXd(), q, PostureGains{0.1, 0.0}, dq0);
  EXPECT_NEAR(dq0(0), 0.1 * 0.25 * -0.5, 1e-15);  // half range 2: weight 1/4 of joint 2's
  EXPECT_NEAR(dq0(1), 0.1 * 1.0 * -0.5, 1e-15);   // the narrowest joint
  EXPECT_NEAR(dq0(2), 0.1 * 1.0 * 0.5, 1e-15);

  // A preferred posture replaces the middle.
  const Eigen::Vector3d preferred(1.0, 0.0, -2.0);
  posture_motion(lower, upper, preferred, preferred, PostureGains{0.1, 0.0}, dq0);
  EXPECT_LT(dq0.norm(), 1e-15);
}

TEST(PostureMotion, PushesAwayFromANearLimitWithTheClampedChanDubeyGradient) {
  const Eigen::Vector2d lower(-1.0, -1.0), upper(1.0, 1.0);
  // Chan-Dubey: dH/dq = r^2 (2q - u - l) / (4 (u - q)^2 (q - l)^2), r = 2: at q = 0.5,
  // 4 * 1 / (4 * 0.25 * 2.25) = 1.78, clamped to 1; at q = 0.1, 0.8 / (4 * 0.81 * 1.21) = 0.204.
  const Eigen::Vector2d q(0.5, 0.1);
  Eigen::VectorXd dq0(2);
  posture_motion(lower, upper, Eigen::VectorXd(), q, PostureGains{0.0, 0.3}, dq0);
  EXPECT_NEAR(dq0(0), -0.3, 1e-15);
  EXPECT_NEAR(dq0(1), -0.3 * 0.8 / (4.0 * 0.81 * 1.21), 1e-12);
}

}  // namespace
}  // namespace maintbot
