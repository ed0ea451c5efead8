#include "maintbot/motion/timed_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "maintbot/core/error.hpp"

namespace maintbot::motion {
namespace {

robot::VectorX vec(std::initializer_list<double> v) {
  robot::VectorX x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

TEST(RestToRestTime, IsTheSlowestJointsTriangleOrTrapezoid) {
  const robot::VectorX v = vec({1.0, 2.0});
  const robot::VectorX a = vec({4.0, 1.0});
  // Joint 0: 2 rad at 1 rad/s, 4 rad/s^2: trapezoid 2/1 + 1/4 = 2.25 s. Joint 1: 0.5 rad,
  // v^2/a = 4 > 0.5: triangle 2 sqrt(0.5/1) = 1.414 s.
  EXPECT_NEAR(rest_to_rest_time(vec({0, 0}), vec({2.0, 0.5}), v, a), 2.25, 1e-12);
  // Joint 1 alone over 6 rad: trapezoid 6/2 + 2/1 = 5 s.
  EXPECT_NEAR(rest_to_rest_time(vec({0, 0}), vec({0.0, -6.0}), v, a), 5.0, 1e-12);
  EXPECT_EQ(rest_to_rest_time(vec({1, 1}), vec({1, 1}), v, a), 0.0);
}

TEST(RestToRestTime, NoSynchronizedSegmentIsFasterAndAStraightOneOfTheSlowestJointMatches) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> q(-3.0, 3.0), lim(0.5, 4.0);
  for (int k = 0; k < 200; ++k) {
    const robot::VectorX v = vec({lim(rng), lim(rng), lim(rng)});
    const robot::VectorX a = vec({lim(rng), lim(rng), lim(rng)});
    const robot::VectorX q0 = vec({q(rng), q(rng), q(rng)}), q1 = vec({q(rng), q(rng), q(rng)});
    const double bound = rest_to_rest_time(q0, q1, v, a);
    EXPECT_LE(bound, TimedPath({q0, q1}, v, a).duration() + 1e-9);
    // With the same ratio v/a on every joint the synchronized profile is limited by one joint
    // for both, and is exactly as fast as the bound.
    const robot::VectorX a_same = v * 2.0;
    EXPECT_NEAR(rest_to_rest_time(q0, q1, v, a_same), TimedPath({q0, q1}, v, a_same).duration(),
                1e-9);
  }
}

TEST(RestToRestTime, RefusesLimitsThatAreNotPositive) {
  EXPECT_THROW((void)rest_to_rest_time(vec({0}), vec({1}), vec({0.0}), vec({1.0})), InputError);
  EXPECT_THROW((void)rest_to_rest_time(vec({0}), vec({1, 2}), vec({1.0}), vec({1.0})), InputError);
}

}  // namespace
}  // namespace maintbot::motion
