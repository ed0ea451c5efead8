// The sampled sphere S: lattice size, unit norms, uniformity against analytic cap areas, and the
// exact contact directions added once.
#include "maintbot/planning/sphere.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace maintbot::planning {
namespace {

TEST(SphereSamples, LatticeHasTheRequestedSizeOfUnitDirections) {
  const SphereSamples s(4096);
  ASSERT_EQ(s.size(), 4096u);
  EXPECT_EQ(s.lattice_size(), 4096u);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(s.direction(i).norm(), 1.0, 1e-12) << i;
}

// A cap {d·u > c} covers (1 − c)/2 of the sphere. The lattice puts its points in equal-area z
// bands, so about the z axis the count is exact: z_i = 1 − (2i+1)/n > 0.5 ⇔ i < n/4 − 1/2.
TEST(SphereSamples, CapAboutZHoldsExactlyItsAreaShare) {
  const SphereSamples s(4096);
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) count += s.z()[i] > 0.5;
  EXPECT_EQ(count, 1024u);
}

// About any other axis the share is statistical; a Fibonacci lattice's discrepancy is far below
// 1% of n at n = 4096.
TEST(SphereSamples, CapsAboutOtherAxesHoldTheirAreaShareWithinOnePercent) {
  const SphereSamples s(4096);
  for (const Vector3& u : {Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 2, 3).normalized(),
                           Vector3(-1, 0.5, -0.2).normalized()}) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < s.size(); ++i) count += s.direction(i).dot(u) > 0.5;
    EXPECT_NEAR(static_cast<double>(count), 1024.0, 41.0) << u.transpose();
  }
}

TEST(SphereSamples, ExtrasJoinOnceAndExactly) {
  const std::vector<Vector3> extra{Vector3::UnitZ(), Vector3(0, 0, 2), -Vector3::UnitX(),
                                   Vector3::UnitZ()};
  const SphereSamples s(100, extra);
  ASSERT_EQ(s.size(), 102u);  // +z three times (once scaled) is one sample; −x is the other
  const std::size_t iz = s.find_extra(Vector3::UnitZ());
  ASSERT_LT(iz, s.size());
  EXPECT_GE(iz, 100u);
  EXPECT_EQ(s.direction(iz), Vector3::UnitZ());
  EXPECT_EQ(s.find_extra(Vector3::UnitY()), s.size());
}

TEST(SphereSamples, RejectsEmptyLatticeAndZeroExtra) {
  EXPECT_THROW(SphereSamples(0), std::invalid_argument);
  const std::vector<Vector3> zero{Vector3::Zero()};
  EXPECT_THROW(SphereSamples(10, zero), std::invalid_argument);
}

TEST(SphereSamples, SpacingIsTheMeanAngularDistance) {
  EXPECT_NEAR(SphereSamples(4096).spacing(), std::sqrt(4.0 * M_PI / 4096.0), 1e-15);
}

}  // namespace
}  // namespace maintbot::planning
