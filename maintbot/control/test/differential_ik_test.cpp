#include "maintbot/control/differential_ik.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "maintbot/control/test/arm_kinematics.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::control {
namespace {

using testing::ArmKinematics;

constexpr double kT = 0.02;

JointVector well_conditioned_q() {
  JointVector q(kNumJoints);
  q << 0.3, 0.7, 0.2, 1.1, -0.4, 0.9;
  return q;
}

TEST(ArmKinematics, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  // The test kinematics themselves: column j of J is the twist of T for q̇ = e_j.
  const ArmKinematics arm;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  constexpr double kH = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q(kNumJoints);
    for (int i = 0; i < 6; ++i) q(i) = angle(rng);
    const JointMatrix J = arm.jacobian(q);
    for (int j = 0; j < 6; ++j) {
      const Pose plus = arm.forward(q + kH * JointVector::Unit(kNumJoints, j));
      const Pose minus = arm.forward(q - kH * JointVector::Unit(kNumJoints, j));
      Twist numeric;
      numeric.head<3>() = (plus.translation() - minus.translation()) / (2 * kH);
      numeric.tail<3>() = rotation_vector(plus.linear() * minus.linear().transpose()) / (2 * kH);
      EXPECT_LT((numeric - J.col(j)).norm(), 1e-8);
    }
  }
}

DifferentialIk make_ik(const JointLimits& limits = JointLimits{},
                       const DifferentialIkParams& params = DifferentialIkParams{}) {
  DifferentialIk ik;
  ik.configure(params, limits, kT);
  return ik;
}

TEST(DifferentialIk, TracksTwistExactlyAwayFromSingularities) {
  const ArmKinematics arm;
  DifferentialIk ik = make_ik();
  const JointVector q = well_conditioned_q();
  const JointMatrix J = arm.jacobian(q);
  Twist V;
  V << 0.05, -0.02, 0.03, 0.1, 0.05, -0.2;
  JointVector qd(kNumJoints);
  ASSERT_EQ(ik.update(J, q, V, qd), ControlStatus::kOk);
  ASSERT_GT(ik.min_singular_value(), DifferentialIkParams{}.singular_value_threshold);
  EXPECT_EQ(ik.damping(), 0.0);
  // Undamped and unsaturated: the exact inverse.
  EXPECT_LT((J * qd - V).norm(), 1e-10);
}

// Reference: damped least squares from a full SVD, Σ σ/(σ² + λ²) v uᵀ V, with λ² from the
// smallest singular value of the whole J (the law of DifferentialIkParams).
JointVector reference_dls(const JointMatrix& J, const JointMatrix& J_free, const Twist& V) {
  const DifferentialIkParams params;
  const Eigen::MatrixXd J_dense = J;
  const Eigen::JacobiSVD<Eigen::MatrixXd> whole(J_dense);
  const double ratio = whole.singularValues()(5) / params.singular_value_threshold;
  const double lambda2 =
      ratio < 1.0 ? params.max_damping * params.max_damping * (1.0 - ratio * ratio) : 0.0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(J_free),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(J.cols());
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) {
    const double s = svd.singularValues()(i);
    if (s > 1e-12) x += s / (s * s + lambda2) * svd.matrixU().col(i).dot(V) * svd.matrixV().col(i);
  }
  return x;
}

TEST(DifferentialIk, MatchesTheDampedSvdSolutionAwayFromAndNearSingularities) {
  // The IK solves the normal equations by Cholesky; it must equal the SVD formula, undamped
  // (random postures) and damped (q2, q4, q6 near 0, the stretched singularity), also when a
  // joint saturates and the others take the residual twist.
  const ArmKinematics arm;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  std::uniform_real_distribution<double> small(-0.02, 0.02);
  std::uniform_real_distribution<double> speed(-0.2, 0.2);
  JointLimits loose;
  loose.velocity_max.setConstant(1e6);
  JointLimits joint1_capped = loose;
  joint1_capped.velocity_max(0) = 1e-3;
  int limited_trials = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const bool near_singular = trial % 2 == 1;
    JointVector q(kNumJoints);
    for (int i = 0; i < 6; ++i) q(i) = near_singular && i % 2 == 1 ? small(rng) : angle(rng);
    const JointMatrix J = arm.jacobian(q);
    Twist V;
    for (int i = 0; i < 6; ++i) V(i) = speed(rng);
    DifferentialIk ik = make_ik(loose);
    JointVector qd(kNumJoints);
    ASSERT_EQ(ik.update(J, q, V, qd), ControlStatus::kOk) << trial;
    const JointVector expected = reference_dls(J, J, V);
    EXPECT_LT((qd - expected).norm(), 1e-9 * (1.0 + expected.norm())) << trial;

    DifferentialIk capped = make_ik(joint1_capped);
    if (capped.update(J, q, V, qd) != ControlStatus::kLimited) continue;
    ++limited_trials;
    ASSERT_EQ(capped.saturated_joints(), 1) << trial;
    JointMatrix J_free = J;
    J_free.col(0).setZero();
    const JointVector rest = reference_dls(J, J_free, V - J.col(0) * qd(0));
    EXPECT_LT((qd.tail(5) - rest.tail(5)).norm(), 1e-9 * (1.0 + rest.norm())) << trial;
  }
  EXPECT_GT(limited_trials, 20);  // the saturated re-solve was exercised
}

TEST(DifferentialIk, StaysBoundedNearTheStretchedSingularity) {
  // q2 = q4 = q6 ≈ 0 stands the arm straight up with the rolls 1, 3, 5 aligned (rank 4 at q=0).
  const ArmKinematics arm;
  JointLimits loose;
  loose.velocity_max.setConstant(1e6);  // see the pure DLS bound, not the speed limit
  const DifferentialIkParams params;
  DifferentialIk ik = make_ik(loose, params);
  JointVector q(kNumJoints);
  q << 0.1, 1e-5, 0.2, 1e-5, -0.3, 1e-5;
  const JointMatrix J = arm.jacobian(q);
  // Sideways translation and a twist about the arm axis: both need the lost directions.
  for (int direction = 0; direction < 6; ++direction) {
    const Twist V = 0.1 * Twist::Unit(direction);
    JointVector qd(kNumJoints);
    ASSERT_NE(ik.update(J, q, V, qd), ControlStatus::kStoppedNonFinite);
    ASSERT_LT(ik.min_singular_value(), 1e-3);
    // λ² = λ_max² (1 − (σ/ε)²) ≈ λ_max², and no gain exceeds max σ/(σ²+λ²) = 1/(2λ).
    EXPECT_NEAR(ik.damping(), params.max_damping, 1e-3);
    EXPECT_LE(qd.norm(), V.norm() / (2.0 * ik.damping()) * (1 + 1e-9)) << direction;
  }
  // With the LWA4p's 2 rad/s limits every joint stays within them.
  DifferentialIk limited = make_ik();
  JointVector qd(kNumJoints);
  (void)limited.update(J, q, Twist::Constant(0.1), qd);
  EXPECT_LE(qd.cwiseAbs().maxCoeff(), 2.0 + 1e-12);
}

TEST(DifferentialIk, RespectsJointPositionAndVelocityLimits) {
  // Push joint 2 (limit 2.094 rad) into its limit with a twist that only it could deliver,
  // integrating the commands for 10 s at 50 Hz: it stops short of the limit minus the margin.
  const ArmKinematics arm;
  const JointLimits limits;
  const DifferentialIkParams params;
  DifferentialIk ik = make_ik(limits, params);
  JointVector q = well_conditioned_q();
  q(1) = 1.9;
  double max_q2 = q(1);
  int saturated_cycles = 0;
  for (int k = 0; k < 500; ++k) {
    const JointMatrix J = arm.jacobian(q);
    const Twist V = J.col(1) * 1.5;  // 1.5 rad/s on joint 2 alone, if it could
    JointVector qd(kNumJoints);
    const ControlStatus status = ik.update(J, q, V, qd);
    ASSERT_FALSE(is_stop(status));
    if (status == ControlStatus::kLimited) ++saturated_cycles;
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(std::abs(qd(i)), limits.velocity_max(i) + 1e-12);
    }
    q += qd * kT;
    max_q2 = std::max(max_q2, q(1));
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(q(i), limits.position_max(i) - params.joint_limit_margin + 1e-9) << i;
      EXPECT_GE(q(i), limits.position_min(i) + params.joint_limit_margin - 1e-9) << i;
    }
  }
  EXPECT_GT(saturated_cycles, 0);
  // It did get close: the braking bound lets it approach the margin asymptotically.
  EXPECT_GT(max_q2, limits.position_max(1) - params.joint_limit_margin - 0.01);
}

TEST(DifferentialIk, SaturatedJointLeavesTheRestOfTheTaskToTheOthers) {
  // Joint 1 capped at 0.05 rad/s; a twist needing 0.5 rad/s on joint 1 and others. The others
  // are re-solved for the residual, so the error is smaller than plain uniform scaling leaves.
  const ArmKinematics arm;
  JointLimits limits;
  limits.velocity_max(0) = 0.05;
  DifferentialIk ik = make_ik(limits);
  const JointVector q = well_conditioned_q();
  const JointMatrix J = arm.jacobian(q);
  JointVector wanted(kNumJoints);
  wanted << 0.5, 0.2, -0.1, 0.1, 0.3, -0.2;
  const Twist V = J * wanted;
  JointVector qd(kNumJoints);
  ASSERT_EQ(ik.update(J, q, V, qd), ControlStatus::kLimited);
  EXPECT_NEAR(qd(0), 0.05, 1e-12);
  const JointVector scaled = wanted * (0.05 / 0.5);
  EXPECT_LT((J * qd - V).norm(), (J * scaled - V).norm());
}

// A 7-joint arm: a random 6×7 Jacobian (full rank, well conditioned) and ±2.5 rad limits.
JointLimits seven_joint_limits() {
  JointLimits limits;
  limits.position_min = JointVector::Constant(7, -2.5);
  limits.position_max = JointVector::Constant(7, 2.5);
  limits.position_max(3) = -0.1;  // an elbow-like joint whose middle is not 0
  limits.velocity_max = JointVector::Constant(7, 2.0);
  limits.acceleration_max = JointVector::Constant(7, 4.0);
  return limits;
}

TEST(DifferentialIk, ARedundantArmDoesTheTaskExactlyAndMovesTowardsTheMiddleInTheNullSpace) {
  // Unsaturated and undamped: qd = J⁺V + (I − J⁺J) qd_0, the task to round-off and the
  // secondary motion's null-space part, which can only lower the posture cost (qd_0ᵀ P qd_0 ≥ 0).
  const JointLimits limits = seven_joint_limits();
  for (const unsigned seed : {1U, 2U, 3U, 4U, 5U}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    JointMatrix J(6, 7);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 7; ++c) J(r, c) = unit(rng);
    }
    J.leftCols(6) += 2.0 * Eigen::Matrix<double, 6, 6>::Identity();  // well conditioned
    JointVector q(7);
    for (int i = 0; i < 7; ++i) q(i) = 0.5 * unit(rng);
    q(3) = -2.0;  // far from the elbow's middle (-1.3)
    Twist V;
    for (int k = 0; k < 6; ++k) V(k) = 0.02 * unit(rng);
    DifferentialIk ik = make_ik(limits);
    JointVector qd(7);
    ASSERT_EQ(ik.update(J, q, V, qd), ControlStatus::kOk) << "seed " << seed;
    ASSERT_EQ(ik.damping(), 0.0);
    EXPECT_LT((J * qd - V).norm(), 1e-10) << "seed " << seed;

    const Eigen::MatrixXd Jd = J;
    const Eigen::MatrixXd pinv = Jd.completeOrthogonalDecomposition().pseudoInverse();
    const Eigen::VectorXd qd0 = ik.secondary_motion();
    const Eigen::VectorXd null_part = qd0 - pinv * (Jd * qd0);
    const Eigen::VectorXd expected = pinv * V + null_part;
    EXPECT_LT((Eigen::VectorXd(qd) - expected).norm(), 1e-10) << "seed " << seed;
    EXPECT_GT(qd0.dot(null_part), 0.0) << "seed " << seed;
    // The elbow's secondary motion points to the middle of its range.
    EXPECT_GT(qd0(3), 0.0);
  }
}

TEST(DifferentialIk, ASixJointArmHasNoSecondaryMotion) {
  const ArmKinematics arm;
  DifferentialIk ik = make_ik();
  const JointVector q = well_conditioned_q();
  JointVector qd(kNumJoints);
  ASSERT_EQ(ik.update(arm.jacobian(q), q, Twist::Zero(), qd), ControlStatus::kOk);
  EXPECT_TRUE(ik.secondary_motion().isZero());
  EXPECT_TRUE(qd.isZero());
}

TEST(DifferentialIk, RejectsNonFiniteInputsAndBadParameters) {
  const ArmKinematics arm;
  DifferentialIk ik = make_ik();
  const JointVector q = well_conditioned_q();
  JointMatrix J = arm.jacobian(q);
  J(2, 3) = std::nan("");
  JointVector qd = JointVector::Ones(kNumJoints);
  EXPECT_EQ(ik.update(J, q, Twist::Zero(), qd), ControlStatus::kStoppedNonFinite);
  EXPECT_TRUE(qd.isZero());

  DifferentialIk bad;
  JointLimits limits;
  limits.position_min(2) = limits.position_max(2);
  EXPECT_THROW(bad.configure(DifferentialIkParams{}, limits, kT), InputError);
  DifferentialIkParams params;
  params.max_damping = -0.1;
  EXPECT_THROW(bad.configure(params, JointLimits{}, kT), InputError);
}

}  // namespace
}  // namespace maintbot::control
