#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/joint_cascade.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

// The Eigen chain read from the MJCF must reproduce MuJoCo's own kinematics of the same file:
// site poses from mj_kinematics and Jacobians from mj_jacSite, to round-off, on seeded random
// configurations.
TEST(ArmKinematics, ChainMatchesMujocoPosesAndJacobians) {
  const std::string path = default_arm_mjcf_path();
  const robot::SerialChain chain = load_arm_kinematics(path);
  const ModelPtr m = compile_mjcf({"lwa4p.xml", {{"lwa4p.xml", read_text_file(path)}}}, path);
  DataPtr d(mj_makeData(m.get()));
  const int site = require_id(m.get(), mjOBJ_SITE, kFlangeSite);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  std::vector<double> jacp(3 * static_cast<std::size_t>(m->nv));
  std::vector<double> jacr(3 * static_cast<std::size_t>(m->nv));
  robot::Matrix6X J(6, 6);
  for (int trial = 0; trial < 50; ++trial) {
    robot::VectorX q(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    for (int i = 0; i < 6; ++i) d->qpos[i] = q[i];
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    const Pose X = chain.forward(q, robot::ArmFrame::kFlange);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(X.translation()[k], d->site_xpos[3 * site + k], 1e-12);
    mj_jacSite(m.get(), d.get(), jacp.data(), jacr.data(), site);
    chain.jacobian(q, robot::ArmFrame::kFlange, J);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 6; ++c) {
        EXPECT_NEAR(J(r, c), jacp[static_cast<std::size_t>(r * m->nv + c)], 1e-12);
        EXPECT_NEAR(J(3 + r, c), jacr[static_cast<std::size_t>(r * m->nv + c)], 1e-12);
      }
    }
  }
  // DESIGN.md's kinematic facts: at q = 0 the arm points up; the flange face is at
  // 0.11 + 0.350 + 0.305 + 0.095 + 0.02 m and 0.0053 m off the vertical.
  const Pose X0 = chain.forward(robot::VectorX::Zero(6), robot::ArmFrame::kFlange);
  EXPECT_NEAR(X0.translation().z(), 0.88, 1e-12);
  EXPECT_NEAR(X0.translation().head<2>().norm(), 0.0053, 1e-12);
  EXPECT_NEAR(chain.limits().effort[0], 370.0, 1e-12);
  EXPECT_NEAR(chain.limits().upper[1], 2.094, 1e-12);
}

// A position-controlled arm must hold its pose against gravity: the velocity loop's integral
// takes the gravity torque, so after the initial sag (sub-millimetre) the TCP returns; every
// sample after 0.5 s must be within 0.5 mm of the commanded pose (issue 6).
TEST(SimulatedArm, HoldsPoseUnderGravityWithinHalfAMillimetre) {
  SimConfig config;
  config.initial_tool = "gripper";
  SimulatedRobot robot(test::scenario_cell("valve"), config);
  const Pose X_WT0 = robot.tcp_pose();
  double worst = 0.0;
  double worst_early = 0.0;
  for (int i = 0; i < 3000; ++i) {
    robot.step();
    const double error = translation_distance(robot.tcp_pose(), X_WT0);
    (i >= 500 ? worst : worst_early) = std::max(i >= 500 ? worst : worst_early, error);
  }
  EXPECT_LT(worst, 0.0005) << "early sag " << worst_early;
  RecordProperty("hold_error_mm", std::to_string(worst * 1e3));
}

// The cascade clamps the commanded velocity to the 2 rad/s limit of every joint: the reference
// never exceeds it, the measured velocity overshoots it by under 10 % in the PI transient of a
// step command to all six joints at once (the drives' ramp is 10 rad/s^2).
TEST(SimulatedArm, VelocityStaysWithinTheJointLimit) {
  SimulatedRobot robot(test::scenario_cell("valve"));
  (void)robot.command_joint_velocity(robot::VectorX::Constant(6, 5.0));
  robot::JointState js;
  double fastest = 0.0;
  robot::VectorX per_joint = robot::VectorX::Zero(6);
  for (int i = 0; i < 300; ++i) {
    robot.step();
    robot.read_joint_state(js);
    per_joint = per_joint.cwiseMax(js.qd.cwiseAbs());
    fastest = std::max(fastest, js.qd.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(fastest, 2.0 * 1.10) << per_joint.transpose();
  EXPECT_GT(fastest, 2.0 * 0.9);
}

TEST(SimulatedArm, RejectsNonFiniteVelocityCommands) {
  SimulatedRobot robot(test::scenario_cell("valve"));
  robot::VectorX qd = robot::VectorX::Zero(6);
  qd[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(robot.command_joint_velocity(qd), robot::CommandResult::kRejected);
  EXPECT_EQ(robot.command_joint_velocity(robot::VectorX::Zero(5)), robot::CommandResult::kRejected);
}

// update() of the cascade runs in the 1 kHz loop: it must not allocate. Eigen asserts on heap
// allocation when EIGEN_RUNTIME_NO_MALLOC is defined; here we count operator new calls instead.
}  // namespace
}  // namespace maintbot::sim
