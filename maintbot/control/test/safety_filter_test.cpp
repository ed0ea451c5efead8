#include "maintbot/control/safety_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include "maintbot/core/error.hpp"

namespace maintbot::control {
namespace {

constexpr double kT = 0.02;

// Cycle count for the randomized tests: MAINTBOT_SAFETY_CYCLES raises it (e.g. 10000000).
int random_cycles() {
  const char* value = std::getenv("MAINTBOT_SAFETY_CYCLES");
  return value != nullptr ? std::max(1, std::atoi(value)) : 50000;
}

SafetyFilter make_filter() {
  SafetyFilter filter;
  filter.configure(SafetyLimits{}, JointLimits{}, kT);
  return filter;
}

// Seeded adversarial inputs: persistent pushes far beyond the limits (so the joints run into
// their position limits), sudden reversals, 1 % non-finite values, 1 % stale stamps and 1 %
// contact forces above the bound. The joint positions integrate the filter's own output, as a
// robot that follows its commands would. Every limit must hold on every cycle.
TEST(SafetyFilter, RandomInputsNeverExceedLimits) {
  const SafetyLimits limits;
  const JointLimits joints;
  SafetyFilter filter = make_filter();
  std::mt19937 rng(20240517);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  std::uniform_int_distribution<int> hold(1, 200);

  JointVector q(kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) {
    q(i) = joints.position_min(i) +
           (0.5 + 0.4 * unit(rng)) * (joints.position_max(i) - joints.position_min(i));
  }
  Twist twist_push = Twist::Zero();
  JointVector joint_push = JointVector::Zero(kNumJoints);
  int hold_left = 0;
  Twist last_twist = Twist::Zero();
  JointVector last_qd = JointVector::Zero(kNumJoints);
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  int stops = 0;
  int limited = 0;
  const int cycles = random_cycles();
  for (int k = 0; k < cycles; ++k) {
    if (hold_left-- <= 0) {
      hold_left = hold(rng);
      for (int i = 0; i < 6; ++i) {
        twist_push(i) = 5.0 * unit(rng);
        joint_push(i) = 10.0 * unit(rng);
      }
    }
    Twist V = twist_push;
    JointVector qd = joint_push;
    if (chance(rng) < 0.01) V(static_cast<int>(6 * chance(rng)) % 6) = kNaN;
    if (chance(rng) < 0.01) qd(static_cast<int>(6 * chance(rng)) % 6) = kNaN;
    const double now = k * kT;
    SensorStamps stamps{now, now - 0.01, now - 0.01, now - 0.1, true};
    if (chance(rng) < 0.01) stamps.wrench = now - 1.0;
    Wrench F = Wrench::Zero();
    F(2) = chance(rng) < 0.01 ? 120.0 : 40.0 * chance(rng);

    ControlStatus status = combine(filter.check_sensors(stamps), filter.check_contact(F));
    if (!is_stop(status)) status = combine(status, filter.limit_twist(V));
    if (!is_stop(status)) status = combine(status, filter.limit_joint_velocity(q, qd));
    if (is_stop(status)) {
      filter.stop(V, qd);
      ++stops;
    }
    if (status == ControlStatus::kLimited) ++limited;

    ASSERT_TRUE(V.allFinite() && qd.allFinite()) << "cycle " << k;
    // Tolerances are round-off: 1e-12 of the bounds.
    ASSERT_LE(V.head<3>().norm(), limits.max_linear_velocity * (1 + 1e-12));
    ASSERT_LE(V.tail<3>().norm(), limits.max_angular_velocity * (1 + 1e-12));
    // A stop goes to zero at once (the robot's cascade decelerates, safety_filter.hpp); every
    // other change is within the acceleration limits.
    if (is_stop(status)) {
      ASSERT_TRUE(V.isZero() && qd.isZero());
    } else {
      ASSERT_LE((V - last_twist).head<3>().norm(),
                limits.max_linear_acceleration * kT * (1 + 1e-12) + 1e-15)
          << "cycle " << k;
      ASSERT_LE((V - last_twist).tail<3>().norm(),
                limits.max_angular_acceleration * kT * (1 + 1e-12) + 1e-15)
          << "cycle " << k;
    }
    for (int i = 0; i < kNumJoints; ++i) {
      ASSERT_LE(std::abs(qd(i)), joints.velocity_max(i) * (1 + 1e-12)) << "cycle " << k;
      if (!is_stop(status)) {
        ASSERT_LE(std::abs(qd(i) - last_qd(i)), joints.acceleration_max(i) * kT * (1 + 1e-9))
            << "cycle " << k << " joint " << i;
      }
    }
    q += qd * kT;
    for (int i = 0; i < kNumJoints; ++i) {
      ASSERT_LE(q(i), joints.position_max(i) + 1e-12) << "cycle " << k << " joint " << i;
      ASSERT_GE(q(i), joints.position_min(i) - 1e-12) << "cycle " << k << " joint " << i;
    }
    last_twist = V;
    last_qd = qd;
  }
  // The inputs really did provoke both stops and limiting (about 4 % of cycles stop).
  EXPECT_GT(stops, cycles / 50);
  EXPECT_GT(limited, cycles / 2);
}

TEST(SafetyFilter, ContactForceLimitStopsMotion) {
  const SafetyFilter filter = make_filter();
  Wrench F = Wrench::Zero();
  F(2) = 79.0;
  EXPECT_EQ(filter.check_contact(F), ControlStatus::kOk);
  F(0) = 20.0;  // |f| = 81.5 N > 80 N
  EXPECT_EQ(filter.check_contact(F), ControlStatus::kStoppedForceLimit);
  F = Wrench::Zero();
  F(4) = 10.5;  // 10.5 N·m > 10 N·m
  EXPECT_EQ(filter.check_contact(F), ControlStatus::kStoppedForceLimit);
  F(4) = std::nan("");
  EXPECT_EQ(filter.check_contact(F), ControlStatus::kStoppedNonFinite);
}

TEST(SafetyFilter, WatchdogStopsOnStaleSensorData) {
  const SafetyFilter filter = make_filter();
  SensorStamps stamps{10.0, 9.96, 9.96, 9.0, false};
  EXPECT_EQ(filter.check_sensors(stamps), ControlStatus::kOk);
  stamps.features_needed = true;  // images 1 s old, 0.2 s allowed
  EXPECT_EQ(filter.check_sensors(stamps), ControlStatus::kStoppedStaleSensor);
  stamps.features = 9.85;
  EXPECT_EQ(filter.check_sensors(stamps), ControlStatus::kOk);
  stamps.joint_state = 9.94;  // 60 ms > 50 ms
  EXPECT_EQ(filter.check_sensors(stamps), ControlStatus::kStoppedStaleSensor);
  stamps.joint_state = std::nan("");
  EXPECT_EQ(filter.check_sensors(stamps), ControlStatus::kStoppedStaleSensor);
}

TEST(SafetyFilter, NonFiniteCommandsBecomeZero) {
  SafetyFilter filter = make_filter();
  Twist V = Twist::Constant(0.01);
  V(3) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(filter.limit_twist(V), ControlStatus::kStoppedNonFinite);
  EXPECT_TRUE(V.isZero());
  JointVector qd = JointVector::Constant(kNumJoints, 0.01);
  qd(5) = std::nan("");
  EXPECT_EQ(filter.limit_joint_velocity(JointVector::Zero(kNumJoints), qd),
            ControlStatus::kStoppedNonFinite);
  EXPECT_TRUE(qd.isZero());
}

TEST(SafetyFilter, ScalingKeepsTheTwistDirection) {
  SafetyFilter filter = make_filter();
  Twist V = Twist::Zero();
  for (int k = 0; k < 100; ++k) {
    V << 1.0, 2.0, 0.0, 0.0, 0.0, 0.0;
    (void)filter.limit_twist(V);
  }
  // 0.25 m/s along (1, 2, 0)/√5.
  EXPECT_NEAR(V.head<3>().norm(), 0.25, 1e-12);
  EXPECT_NEAR(V(1) / V(0), 2.0, 1e-12);
}

TEST(SafetyFilter, RejectsInvalidLimits) {
  SafetyFilter filter;
  SafetyLimits limits;
  limits.max_contact_force = -1.0;
  EXPECT_THROW(filter.configure(limits, JointLimits{}, kT), InputError);
  JointLimits joints;
  joints.velocity_max(3) = std::nan("");
  EXPECT_THROW(filter.configure(SafetyLimits{}, joints, kT), InputError);
}

}  // namespace
}  // namespace maintbot::control
