#include "maintbot/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "maintbot/core/error.hpp"

namespace maintbot::robot {
namespace {

JointLimits limits_for(int n) {
  return {VectorX::Constant(n, -3.0), VectorX::Constant(n, 3.0), VectorX::Constant(n, 2.0),
          VectorX::Constant(n, 10.0)};
}

Pose translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(x, y, z);
  return X;
}

// Planar 2R arm with links a1, a2 about z: the textbook closed form is the reference.
SerialChain planar_2r(double a1, double a2) {
  std::vector<ChainJoint> joints{{"j1", Pose::Identity(), Vector3::UnitZ()},
                                 {"j2", translation(a1, 0, 0), Vector3::UnitZ()}};
  return SerialChain(Pose::Identity(), std::move(joints), limits_for(2), translation(a2, 0, 0),
                     Pose::Identity(), Pose::Identity());
}

TEST(SerialChain, Planar2RMatchesClosedFormPositionAndJacobian) {
  const double a1 = 0.35;
  const double a2 = 0.305;
  const SerialChain chain = planar_2r(a1, a2);
  const VectorX q = (VectorX(2) << 0.4, -1.1).finished();
  const Pose X = chain.forward(q, ArmFrame::kFlange);
  const double x = a1 * std::cos(q[0]) + a2 * std::cos(q[0] + q[1]);
  const double y = a1 * std::sin(q[0]) + a2 * std::sin(q[0] + q[1]);
  EXPECT_NEAR(X.translation().x(), x, 1e-12);
  EXPECT_NEAR(X.translation().y(), y, 1e-12);
  Matrix6X J(6, 2);
  chain.jacobian(q, ArmFrame::kFlange, J);
  EXPECT_NEAR(J(0, 0), -y, 1e-12);
  EXPECT_NEAR(J(1, 0), x, 1e-12);
  EXPECT_NEAR(J(0, 1), -a2 * std::sin(q[0] + q[1]), 1e-12);
  EXPECT_NEAR(J(5, 1), 1.0, 1e-12);
}

// A spatial 6R chain with rotated joint frames: the Jacobian must equal the finite difference of
// forward kinematics (linear part: dp/dq; angular part: the rotation vector of dR R^T / dq).
TEST(SerialChain, JacobianMatchesFiniteDifferencesOnSeededRandomConfigurations) {
  std::vector<ChainJoint> joints;
  for (int i = 0; i < 6; ++i) {
    std::string name = "j";
    name += std::to_string(i);
    joints.push_back(
        {name, pose_from_xyz_rpy(Vector3(0.01 * i, 0.1, 0.05 * i), Vector3(0.3 * i, 0.2, -0.1)),
         Vector3::UnitZ()});
  }
  const SerialChain chain(pose_from_xyz_rpy(Vector3(0.1, 0, 0.2), Vector3(0, 0, 0.5)),
                          std::move(joints), limits_for(6), translation(0, 0, 0.1),
                          Pose::Identity(), Pose::Identity());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  Matrix6X J(6, 6);
  for (int trial = 0; trial < 100; ++trial) {
    VectorX q(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    chain.jacobian(q, ArmFrame::kFlange, J);
    const Pose X0 = chain.forward(q, ArmFrame::kFlange);
    constexpr double kH = 1e-7;
    for (int i = 0; i < 6; ++i) {
      VectorX qh = q;
      qh[i] += kH;
      const Pose X1 = chain.forward(qh, ArmFrame::kFlange);
      const Vector3 v = (X1.translation() - X0.translation()) / kH;
      const Vector3 w = rotation_vector(X1.linear() * X0.linear().transpose()) / kH;
      EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-5);
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-5);
    }
  }
}

TEST(SerialChain, RejectsNonUnitAxis) {
  std::vector<ChainJoint> joints{{"bad", Pose::Identity(), Vector3(0, 0, 2)}};
  EXPECT_THROW(SerialChain(Pose::Identity(), std::move(joints), limits_for(1), Pose::Identity(),
                           Pose::Identity(), Pose::Identity()),
               InputError);
}

}  // namespace
}  // namespace maintbot::robot
