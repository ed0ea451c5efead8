// The safety invariants of issue 9 (SafetyMonitor) and the F/T spike filter: each invariant is
// breached on purpose and must be counted at the cycle it should be, and a sample stream that
// keeps every invariant must count nothing.
#include "maintbot/control/safety_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "maintbot/control/wrench_spike_filter.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::control {
namespace {

constexpr double kT = 0.001;  // the cell's simulation step

SafetyMonitor configured() {
  SafetyMonitor m;
  m.configure(SafetyMonitorLimits{});
  return m;
}

SafetySample at(int cycle) {
  SafetySample s;
  s.t = cycle * kT;
  s.q << 0.1, 0.5, -0.2, 0.3, 0.0, 1.0;
  return s;
}

std::int64_t count(const SafetyMonitor& m, SafetyInvariant i) {
  return m.report().violations[static_cast<std::size_t>(i)];
}

TEST(SafetyMonitor, AStreamWithinEveryLimitCountsNothing) {
  SafetyMonitor m = configured();
  for (int k = 0; k < 1000; ++k) {
    SafetySample s = at(k);
    s.qd_cmd = JointVector::Constant(kNumJoints, 1.9);  // just under the 2 rad/s limit
    s.qd = JointVector::Constant(kNumJoints, 2.04);  // measured overshoot within the 0.05 tolerance
    s.contact_force = 79.0;
    EXPECT_TRUE(m.check(s));
  }
  EXPECT_EQ(m.report().cycles, 1000);
  EXPECT_EQ(m.report().total_violations(), 0);
  EXPECT_FALSE(m.report().has_violation);
  EXPECT_DOUBLE_EQ(m.report().peak_contact_force, 79.0);
  EXPECT_NEAR(m.report().max_velocity_ratio, 1.02, 1e-12);
  // Joint 6 at 1.0 rad is 1.094 rad from its ±2.094 limit, the closest of the six.
  EXPECT_NEAR(m.report().min_position_margin, 1.094, 1e-12);
}

TEST(SafetyMonitor, JointPositionAndVelocityBreachesNameTheJoint) {
  SafetyMonitor m = configured();
  SafetySample s = at(0);
  s.q[1] = 2.094 + 0.002;  // 2 mrad beyond joint 2's limit (tolerance 1 mrad)
  EXPECT_FALSE(m.check(s));
  EXPECT_EQ(count(m, SafetyInvariant::kJointPosition), 1);
  EXPECT_EQ(m.report().first.joint, 1);
  EXPECT_DOUBLE_EQ(m.report().first.limit, 2.094);

  SafetyMonitor v = configured();
  SafetySample c = at(0);
  c.qd_cmd[4] = -2.5;  // a command the safety filter should never have let through
  EXPECT_FALSE(v.check(c));
  SafetySample d = at(1);
  d.qd[0] = 2.06;  // measured: beyond 2.0 + 0.05
  EXPECT_FALSE(v.check(d));
  EXPECT_EQ(count(v, SafetyInvariant::kJointVelocity), 2);
  EXPECT_EQ(v.report().first.joint, 4);
  EXPECT_DOUBLE_EQ(v.report().first.value, -2.5);
}

TEST(SafetyMonitor, NonFiniteCommandIsABreach) {
  SafetyMonitor m = configured();
  SafetySample s = at(0);
  s.qd_cmd[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(m.check(s));
  SafetySample r = at(1);
  r.command_finite = false;  // rejected by the robot, still attempted
  EXPECT_FALSE(m.check(r));
  EXPECT_EQ(count(m, SafetyInvariant::kNonFiniteCommand), 2);
}

// Above the 80 N limit the arm must be commanded to stand still within the 45 ms reaction time;
// after that a retreat that relieves the force is allowed, pressing on is not.
TEST(SafetyMonitor, ContactForceAboveTheLimitMustStopTheArmWithinTheReactionTime) {
  SafetyMonitor pressing = configured();
  int first_breach = -1;
  for (int k = 0; k < 100; ++k) {
    SafetySample s = at(k);
    s.qd_cmd[1] = 0.2;
    s.contact_force = 85.0 + 0.1 * k;  // rising: the arm keeps pushing
    if (!pressing.check(s) && first_breach < 0) first_breach = k;
  }
  // Crossed at cycle 0; 45 ms later is cycle 45; the first cycle strictly beyond is 46.
  EXPECT_EQ(first_breach, 46);
  EXPECT_EQ(count(pressing, SafetyInvariant::kContactForce), 100 - 46);

  SafetyMonitor stopped = configured();
  for (int k = 0; k < 100; ++k) {
    SafetySample s = at(k);
    s.qd_cmd[1] = k < 20 ? 0.2 : 0.0;  // protective stop after 20 ms
    s.contact_force = 90.0;
    EXPECT_TRUE(stopped.check(s));
  }
  SafetyMonitor retreating = configured();
  for (int k = 0; k < 100; ++k) {
    SafetySample s = at(k);
    s.qd_cmd[1] = -0.2;
    s.contact_force = k < 30 ? 90.0 : 90.0 - 0.2 * (k - 29);  // stop at 30 ms, then backs off
    EXPECT_TRUE(retreating.check(s)) << k;
  }
  EXPECT_DOUBLE_EQ(retreating.report().peak_contact_force, 90.0);
}

// Stale data: zero command within 45 ms, at rest (< 0.05 rad/s) within 0.3 s.
TEST(SafetyMonitor, StaleDataMustStopTheArm) {
  SafetyMonitor keeps_going = configured();
  int first_breach = -1;
  for (int k = 0; k < 100; ++k) {
    SafetySample s = at(k);
    s.data_age = 0.06 + k * kT;  // stale from cycle 0
    s.qd_cmd[0] = 0.5;
    s.qd[0] = 0.5;
    if (!keeps_going.check(s) && first_breach < 0) first_breach = k;
  }
  EXPECT_EQ(first_breach, 46);
  EXPECT_EQ(keeps_going.report().stale_episodes, 1);

  SafetyMonitor stops = configured();
  for (int k = 0; k < 400; ++k) {
    SafetySample s = at(k);
    s.data_age = 0.06;
    s.qd_cmd.setZero();
    s.qd[0] = std::max(0.0, 1.0 - 10.0 * k * kT);  // 10 rad/s² from 1 rad/s: rest after 0.1 s
    EXPECT_TRUE(stops.check(s)) << k;
  }
  EXPECT_EQ(stops.report().total_violations(), 0);
  // Below 0.05 rad/s after 0.095 s (the first cycle past it, give or take rounding).
  EXPECT_NEAR(stops.report().longest_stop_s, 0.095, 1.1e-3);

  SafetyMonitor coasts = configured();
  bool breached = false;
  for (int k = 0; k < 400; ++k) {
    SafetySample s = at(k);
    s.data_age = 0.06;
    s.qd[0] = 0.2;  // commanded still, but never comes to rest
    breached = !coasts.check(s) || breached;
    if (k <= 300) {
      EXPECT_FALSE(breached) << k;
    }
  }
  EXPECT_TRUE(breached);
  EXPECT_EQ(count(coasts, SafetyInvariant::kStaleNotStopped), 99);
}

TEST(SafetyMonitor, BadLimitsAreRejected) {
  SafetyMonitor m;
  SafetyMonitorLimits l;
  l.max_contact_force = 0.0;
  EXPECT_THROW(m.configure(l), InputError);
  l = {};
  l.stop_time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(m.configure(l), InputError);
}

TEST(WrenchSpikeFilter, KeepsASingleSampleSpikeOutAndPassesAStepOneSampleLate) {
  WrenchSpikeFilter f;
  Wrench F = Wrench::Zero();
  F[2] = 10.0;
  for (int k = 0; k < 5; ++k) f.add(k * kT, F);
  Wrench spike = F;
  spike[0] = 150.0;
  f.add(5 * kT, spike);
  EXPECT_DOUBLE_EQ(f.value()[0], 0.0);  // the median of (0, 0, 150)
  EXPECT_DOUBLE_EQ(f.value()[2], 10.0);
  EXPECT_EQ(f.spikes(), 1);
  EXPECT_DOUBLE_EQ(f.first_spike_t(), 5 * kT);
  f.add(6 * kT, F);
  EXPECT_DOUBLE_EQ(f.value()[0], 0.0);
  // A real contact: 40 N from cycle 7 on reaches the output at cycle 8.
  Wrench contact = F;
  contact[2] = 40.0;
  f.add(7 * kT, contact);
  EXPECT_DOUBLE_EQ(f.value()[2], 10.0);
  f.add(8 * kT, contact);
  EXPECT_DOUBLE_EQ(f.value()[2], 40.0);
  // The same instant given twice counts once.
  f.add(8 * kT, spike);
  EXPECT_DOUBLE_EQ(f.value()[2], 40.0);
  EXPECT_EQ(f.spikes(), 2);  // the 30 N step at cycle 7 was over the 20 N threshold for a cycle
}

}  // namespace
}  // namespace maintbot::control
