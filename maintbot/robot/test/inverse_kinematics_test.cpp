// The one IK: on a 6-axis chain it finds a pose it was given from a configuration (so one exists)
// to its tolerance, from starts a few tenths of a radian away, over seeded random goals; it keeps
// every iterate inside the joint limits; a goal out of reach ends unconverged after its
// iterations; on a planar 2R arm it reaches the textbook closed-form solution.
#include "maintbot/robot/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace maintbot::robot {
namespace {

JointLimits limits_for(int n, double range) {
  return {VectorX::Constant(n, -range), VectorX::Constant(n, range), VectorX::Constant(n, 2.0),
          VectorX::Constant(n, 10.0)};
}

Pose translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(x, y, z);
  return X;
}

// A 6R arm in the shape of an industrial one: base yaw, shoulder, elbow, wrist roll-pitch-roll.
SerialChain six_axis(double range) {
  const Vector3 x = Vector3::UnitX();
  const Vector3 z = Vector3::UnitZ();
  std::vector<ChainJoint> joints{
      {"j1", translation(0, 0, 0.1), z},  {"j2", translation(0, 0, 0.1), x},
      {"j3", translation(0, 0, 0.35), x}, {"j4", translation(0, 0, 0.15), z},
      {"j5", translation(0, 0, 0.15), x}, {"j6", translation(0, 0, 0.05), z}};
  return SerialChain(Pose::Identity(), std::move(joints), limits_for(6, range),
                     translation(0, 0, 0.08), Pose::Identity(), Pose::Identity());
}

TEST(InverseKinematics, FindsReachablePosesFromNearbyStartsWithinTolerance) {
  const SerialChain chain = six_axis(3.0);
  const Pose X_LF = chain.frame_on_last_link(ArmFrame::kFlange);
  constexpr PoseTolerance kTolerance{1e-4, 1e-3};
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(-1.5, 1.5);
    std::uniform_real_distribution<double> offset(-0.3, 0.3);
    int converged = 0;
    for (int trial = 0; trial < 50; ++trial) {
      VectorX q_goal(6);
      for (int i = 0; i < 6; ++i) q_goal[i] = angle(rng);
      VectorX q0 = q_goal;
      for (int i = 0; i < 6; ++i) q0[i] += offset(rng);
      const Pose X_WG = chain.forward(q_goal, X_LF);
      const IkResult ik = solve_pose_ik(chain, X_LF, X_WG, q0, kTolerance, {.max_step_rad = 0.3});
      if (!ik.converged) continue;
      ++converged;
      const Vector6 e = pose_error(chain.forward(ik.q, X_LF), X_WG);
      EXPECT_LT(e.head<3>().norm(), kTolerance.position_m);
      EXPECT_LT(e.tail<3>().norm(), kTolerance.angle_rad);
    }
    // Starts within 0.3 rad of a solution: damped least squares gets there.
    EXPECT_GE(converged, 48) << "seed " << seed;
  }
}

TEST(InverseKinematics, EveryIterateStaysInsideTheLimitsAndAnUnreachableGoalDoesNotConverge) {
  const SerialChain chain = six_axis(1.0);  // ±1 rad: much of the workspace is cut off
  const Pose X_LF = chain.frame_on_last_link(ArmFrame::kFlange);
  Pose X_WG = Pose::Identity();
  X_WG.translation() = Vector3(2.0, 0.0, 0.3);  // 2 m away; the arm reaches 0.88 m
  int steps = 0;
  const IkResult ik = solve_ik(
      chain, X_LF, VectorX::Zero(6),
      [&](const Pose& X) {
        ++steps;
        return pose_error(X, X_WG);
      },
      [](const Vector6& e) { return e.norm() < 1e-6; }, {.max_iterations = 40});
  EXPECT_FALSE(ik.converged);
  EXPECT_EQ(ik.iterations, 40);
  EXPECT_EQ(steps, 40);
  EXPECT_TRUE((ik.q.array() <= 1.0).all() && (ik.q.array() >= -1.0).all()) << ik.q.transpose();
}

TEST(InverseKinematics, APositionGoalOfThePlanar2RArmReachesTheClosedForm) {
  // Links 0.4 and 0.3 m about z; the elbow-up closed form for the point (0.5, 0.2).
  std::vector<ChainJoint> joints{{"j1", Pose::Identity(), Vector3::UnitZ()},
                                 {"j2", translation(0.4, 0, 0), Vector3::UnitZ()}};
  const SerialChain chain(Pose::Identity(), std::move(joints), limits_for(2, 3.0),
                          translation(0.3, 0, 0), Pose::Identity(), Pose::Identity());
  const Vector3 p(0.5, 0.2, 0.0);
  const double c2 = (p.squaredNorm() - 0.4 * 0.4 - 0.3 * 0.3) / (2 * 0.4 * 0.3);
  const double q2 = std::acos(c2);
  const double q1 = std::atan2(p.y(), p.x()) - std::atan2(0.3 * std::sin(q2), 0.4 + 0.3 * c2);
  // The goal from the closed form alone: the point, and the link's direction q1 + q2 about z.
  Pose X_WG = Pose::Identity();
  X_WG.translation() = p;
  X_WG.linear() = Eigen::AngleAxisd(q1 + q2, Vector3::UnitZ()).toRotationMatrix();
  const IkResult ik = solve_ik(
      chain, chain.frame_on_last_link(ArmFrame::kFlange), (VectorX(2) << 0.1, 0.5).finished(),
      [&](const Pose& X) { return pose_error(X, X_WG); },
      [](const Vector6& e) { return e.norm() < 1e-10; }, {.max_iterations = 200});
  ASSERT_TRUE(ik.converged);
  EXPECT_NEAR(ik.q[0], q1, 1e-6);
  EXPECT_NEAR(ik.q[1], q2, 1e-6);
}

}  // namespace
}  // namespace maintbot::robot
