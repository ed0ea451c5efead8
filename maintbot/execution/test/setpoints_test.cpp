// The set-point handed to the controller from a skill primitive's hybrid move, and the joint
// limits it obeys.
#include "maintbot/execution/setpoints.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "maintbot/execution/profile.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::execution {
namespace {

std::vector<robot::ChainJoint> seven_joints() {
  std::vector<robot::ChainJoint> joints;
  for (int i = 0; i < 7; ++i) {
    joints.push_back({std::string(1, static_cast<char>('1' + i)),
                      translated(Pose::Identity(), Vector3(0, 0, 0.1)),
                      i % 2 == 0 ? Vector3::UnitZ() : Vector3::UnitY(),
                      robot::JointType::kRevolute});
  }
  return joints;
}

// A task frame turned off the tool axis (a pull across it) keeps its axes in the world whatever
// symmetry turn phi the wrist takes about the tool axis: the goal turns by phi about its own z,
// K's axes in the turned TCP are the skill's; with no turn (R_FK the identity) nothing changes.
TEST(Setpoint, ATurnedTaskFrameKeepsItsWorldAxesUnderTheWristsSymmetryTurn) {
  skills::HybridMove hm;
  hm.frame = TaskFrame::kTool;
  hm.X_WG = Pose::Identity();
  hm.X_WG.linear() = (Eigen::AngleAxisd(std::numbers::pi, Vector3::UnitX()) *
                      Eigen::AngleAxisd(0.3, Vector3::UnitZ()))
                         .toRotationMatrix();
  hm.R_FK = Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), Vector3(0.6, 0.0, 0.8))
                .toRotationMatrix();
  const Rotation R_WK = hm.X_WG.linear() * hm.R_FK;
  for (const double phi : {0.0, 0.5 * std::numbers::pi, std::numbers::pi, -2.0}) {
    const control::Setpoint s = setpoint_of(hm, phi);
    EXPECT_LT((s.X_WG.linear() * s.R_FK - R_WK).norm(), 1e-12) << "phi " << phi;
  }
  hm.R_FK = Rotation::Identity();
  EXPECT_TRUE(setpoint_of(hm, std::numbers::pi).R_FK.isIdentity());
}

// The controller's joint limits are the arm's: positions and speeds always, accelerations where
// the arm states them (its drives file), else the profile's.
TEST(ArmJointLimits, AreTheArmsOwnWithTheProfilesAccelerationWhereTheArmStatesNone) {
  const ExecutionProfile profile = make_profile("fast");
  robot::JointLimits arm{robot::VectorX::Constant(7, -2.0), robot::VectorX::Constant(7, 2.0),
                         robot::VectorX::Constant(7, 2.5), robot::VectorX::Constant(7, 50.0)};
  const robot::SerialChain unstated(Pose::Identity(), seven_joints(), arm, Pose::Identity(),
                                    Pose::Identity(), Pose::Identity());
  control::JointLimits limits = arm_joint_limits(unstated, profile);
  ASSERT_EQ(limits.dof(), 7);
  EXPECT_TRUE((limits.velocity_max.array() == 2.5).all());
  EXPECT_TRUE(
      (limits.acceleration_max.array() == profile.controller.joints.acceleration_max.maxCoeff())
          .all());
  arm.acceleration = robot::VectorX::Constant(7, 10.0);
  const robot::SerialChain stated(Pose::Identity(), seven_joints(), arm, Pose::Identity(),
                                  Pose::Identity(), Pose::Identity());
  limits = arm_joint_limits(stated, profile);
  EXPECT_TRUE((limits.acceleration_max.array() == 10.0).all());
}

}  // namespace
}  // namespace maintbot::execution
