// Shared helpers of the sim tests: scenario cells and simple direct-command motions (joint-space
// moves to inverse-kinematics goals, Cartesian twists through the Jacobian). The controllers of
// the control module are the real thing; these are just enough to drive the cell in a test.
#pragma once

#include <string>

#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::sim::test {

inline model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

inline CellDescription scenario_cell(const std::string& name) {
  return build_cell(scenario(name), default_arm_mjcf_path());
}

// Damped least-squares IK of the TCP (flange * X_FT) to X_WG from q_seed; returns the solution.
inline robot::VectorX solve_ik(const robot::Kinematics& kin, const Pose& X_FT, const Pose& X_WG,
                               robot::VectorX q) {
  const Pose X_LT = kin.frame_on_last_link(robot::ArmFrame::kFlange) * X_FT;
  robot::Matrix6X J(6, kin.dof());
  for (int it = 0; it < 200; ++it) {
    const Vector6 e = pose_error(kin.forward(q, X_LT), X_WG);
    if (e.norm() < 1e-10) break;
    kin.jacobian(q, X_LT, J);
    const Matrix6 JJt = J * J.transpose() + 1e-6 * Matrix6::Identity();
    q += J.transpose() * JJt.ldlt().solve(e);
  }
  return q;
}

// Joint-space move to q_goal with a proportional velocity command; returns the final error norm.
inline double move_joints(SimulatedRobot& robot, const robot::VectorX& q_goal, double seconds) {
  robot::JointState js;
  const auto cycles = static_cast<long>(seconds / robot.control_period_s());
  for (long i = 0; i < cycles; ++i) {
    robot.read_joint_state(js);
    const robot::VectorX e = q_goal - js.q;
    if (e.norm() < 1e-5 && js.qd.norm() < 1e-3) break;
    (void)robot.command_joint_velocity((5.0 * e).cwiseMax(-1.5).cwiseMin(1.5));
    robot.step();
  }
  (void)robot.command_joint_velocity(robot::VectorX::Zero(6));
  robot.read_joint_state(js);
  return (q_goal - js.q).norm();
}

inline double move_tcp(SimulatedRobot& robot, const Pose& X_WG, double seconds) {
  robot::JointState js;
  robot.read_joint_state(js);
  const robot::VectorX q_goal = solve_ik(robot.kinematics(), robot.tool_status().X_FT, X_WG, js.q);
  return move_joints(robot, q_goal, seconds);
}

// Commands the TCP twist V_WT (world frame, about the TCP) for one cycle.
inline void command_tcp_twist(SimulatedRobot& robot, const Twist& V_WT) {
  robot::Matrix6X J(6, 6);
  robot.tcp_jacobian(J);
  const robot::VectorX qd = J.colPivHouseholderQr().solve(V_WT);
  (void)robot.command_joint_velocity(qd);
}

// A pose pointing the tool straight down (tool z = -world z) at p.
inline Pose downward_at(const Vector3& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// Sensor wrench in the world frame (force part).
inline Vector3 force_W(const SimulatedRobot& robot) {
  const Pose X_WS = robot.kinematics().forward(
      [&] {
        robot::JointState js;
        robot.read_joint_state(js);
        return js.q;
      }(),
      robot::ArmFrame::kForceTorque);
  return X_WS.linear() * robot.wrist_wrench().head<3>();
}

}  // namespace maintbot::sim::test
