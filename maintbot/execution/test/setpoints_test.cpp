// The set-point handed to the controller from a skill primitive's hybrid move.
#include "maintbot/execution/setpoints.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace maintbot::execution {
namespace {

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

}  // namespace
}  // namespace maintbot::execution
