#include "maintbot/control/position_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "maintbot/core/error.hpp"

namespace maintbot::control {
namespace {

constexpr AxisMask kAll{true, true, true, true, true, true};

TEST(PositionController, ReachesGoalOnTheAnalyticProfileWithoutOvershoot) {
  // 0.3 m along x at 50 Hz with the defaults (k = 2/s, 0.25 m/s, 1 m/s²). Continuous profile:
  // accelerate 0.25 s (31 mm), cruise until k·e = v_max at e = 0.125 m (0.575 s), then the
  // P-law's exponential e = 0.125 e^{-2t} reaches 1 mm after ln(125)/2 = 2.41 s: 3.24 s in all.
  PositionController controller;
  const PositionControllerParams params;
  constexpr double kT = 0.02;
  controller.configure(params, kT);
  double x = 0.0;
  double previous_v = 0.0;
  double arrival = -1.0;
  for (int k = 0; k < 400; ++k) {
    Vector6 error = Vector6::Zero();
    error(0) = 0.3 - x;
    const Twist V = controller.update(error, kAll);
    EXPECT_LE(std::abs(V(0)), params.max_linear_velocity + 1e-12);
    EXPECT_LE(std::abs(V(0) - previous_v), params.max_linear_acceleration * kT + 1e-12);
    EXPECT_TRUE(V.tail<5>().isZero());
    previous_v = V(0);
    x += V(0) * kT;
    EXPECT_LE(x, 0.3 + 1e-12) << "overshoot at step " << k;
    if (arrival < 0.0 && 0.3 - x < 1e-3) arrival = (k + 1) * kT;
  }
  // Discretization shifts the arrival by a few periods at most.
  EXPECT_NEAR(arrival, 3.24, 0.1);
}

TEST(PositionController, DrivesOnlyMaskedAxesAndRotations) {
  PositionController controller;
  controller.configure(PositionControllerParams{}, 0.001);
  Vector6 error;
  error << 0.1, 0.1, 0.1, 0.2, 0.0, 0.0;
  const AxisMask mask{true, false, false, true, false, false};
  Twist V = Twist::Zero();
  for (int k = 0; k < 100; ++k) V = controller.update(error, mask);
  EXPECT_GT(V(0), 0.0);
  EXPECT_GT(V(3), 0.0);
  EXPECT_EQ(V(1), 0.0);
  EXPECT_EQ(V(2), 0.0);
}

TEST(PositionController, ResetContinuesFromTheGivenVelocity) {
  PositionController controller;
  const PositionControllerParams params;
  controller.configure(params, 0.02);
  Twist V0 = Twist::Zero();
  V0(0) = -0.2;  // moving away from the goal
  controller.reset(V0);
  Vector6 error = Vector6::Zero();
  error(0) = 0.5;
  const Twist V = controller.update(error, kAll);
  // One period of acceleration from -0.2 m/s: 1 m/s² · 0.02 s = 0.02 m/s.
  EXPECT_NEAR(V(0), -0.2 + 0.02, 1e-12);
}

TEST(PositionController, RejectsInvalidParameters) {
  PositionController controller;
  PositionControllerParams params;
  params.gain_linear = -1.0;
  EXPECT_THROW(controller.configure(params, 0.02), InputError);
  params = PositionControllerParams{};
  params.max_angular_velocity = std::nan("");
  EXPECT_THROW(controller.configure(params, 0.02), InputError);
  params = PositionControllerParams{};
  params.gain_linear = 60.0;  // k·T = 1.2 at 50 Hz: the discrete loop would overshoot
  EXPECT_THROW(controller.configure(params, 0.02), InputError);
}

}  // namespace
}  // namespace maintbot::control
