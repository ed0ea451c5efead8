// Shared helpers of the sim tests and benchmarks: scenario cells, simple direct-command motions
// (joint-space moves to inverse-kinematics goals, Cartesian twists through the Jacobian) and the
// task set-ups built on them (a bit on a screw head, a peg grasped in its bore). The controllers
// of the control module are the real thing; these are just enough to drive the cell in a test.
#pragma once

#include <algorithm>
#include <string>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/detail/mujoco_access.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::sim::test {

inline model::Assembly scenario(const std::string& name) {
  return model::load_assembly(data_dir() / "scenarios" / name / "assembly.yaml");
}

inline CellDescription scenario_cell(const std::string& name) {
  return build_cell(scenario(name), default_arm_mjcf_path());
}

// The scenario's cell with one component (and its contacts) taken out first, as a plan would
// have removed it: e.g. the valve's hose, which stands in the way of the screwdriver's housing.
inline CellDescription scenario_cell_without(const std::string& name, const std::string& removed) {
  model::AssemblyData data = scenario(name).data();
  const auto it = std::find_if(data.components.begin(), data.components.end(),
                               [&](const model::Component& c) { return c.name == removed; });
  const auto index = static_cast<std::size_t>(it - data.components.begin());
  data.components.erase(it);
  std::erase_if(data.contacts, [&](const model::Contact& c) { return c.involves(index); });
  for (model::Contact& c : data.contacts) {
    if (c.component_a > index) --c.component_a;
    if (c.component_b > index) --c.component_b;
  }
  return build_cell(model::Assembly(std::move(data)), default_arm_mjcf_path());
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
    q = q.cwiseMax(kin.limits().lower).cwiseMin(kin.limits().upper);
  }
  return q;
}

// IK seeded from the elbow-up home posture turned towards the goal (joint 1 = its azimuth), which
// keeps solutions in the same branch as the home pose for goals in front of the arm.
inline robot::VectorX solve_ik_from_home(const robot::Kinematics& kin, const Pose& X_FT,
                                         const Pose& X_WG, const robot::VectorX& q_home) {
  robot::VectorX seed = q_home;
  seed[0] = std::atan2(X_WG.translation().y(), X_WG.translation().x());
  return solve_ik(kin, X_FT, X_WG, seed);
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

// Moves the TCP to X_WG or, if it reaches better within the wrist's +-2.094 rad, to X_WG turned
// by pi about the tool axis (both tools are symmetric under that turn).
inline double move_tcp(SimulatedRobot& robot, const Pose& X_WG, double seconds) {
  const robot::Kinematics& kin = robot.kinematics();
  const Pose X_FT = robot.tool_status().X_FT;
  const Pose X_LT = kin.frame_on_last_link(robot::ArmFrame::kFlange) * X_FT;
  Pose X_WG_turned = X_WG;
  X_WG_turned.linear() =
      X_WG.linear() * Eigen::AngleAxisd(M_PI, Vector3::UnitZ()).toRotationMatrix();
  const robot::VectorX q_a = solve_ik_from_home(kin, X_FT, X_WG, robot.layout().q_home);
  const robot::VectorX q_b = solve_ik_from_home(kin, X_FT, X_WG_turned, robot.layout().q_home);
  const double e_a = pose_error(kin.forward(q_a, X_LT), X_WG).norm();
  const double e_b = pose_error(kin.forward(q_b, X_LT), X_WG_turned).norm();
  return move_joints(robot, (e_a < 1e-6 || e_a <= e_b) ? q_a : q_b, seconds);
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

// The valve cell without its hose: the screwdriver housing (25 mm to each side of the bit, 35 mm
// above its tip) reaches over the hose top by a millimetre; the plan takes the hose out first.
inline SimulatedRobot valve_with_screwdriver(SimFaults faults = {}) {
  SimConfig config;
  config.initial_tool = "screwdriver";
  config.faults = std::move(faults);
  return SimulatedRobot(scenario_cell_without("valve", "hose"), config);
}

// Puts the screwdriver's bit tip on the head of `screw` (pressed `press` into it), aligned with
// its axis, with a lateral offset; false when the arm did not get there.
[[nodiscard]] inline bool put_bit_on_head(SimulatedRobot& robot, int screw, double press,
                                          const Vector3& offset_W) {
  const int site =
      mj_name2id(MujocoAccess::model(robot), mjOBJ_SITE,
                 ("c_" + std::string(robot.component_names()[screw]) + "_head").c_str());
  const double* p = MujocoAccess::data(robot)->site_xpos + 3 * site;
  const Vector3 p_head(p[0], p[1], p[2]);
  return move_tcp(robot, downward_at(p_head + offset_W + Vector3(0, 0, 0.03)), 3.0) < 1e-3 &&
         move_tcp(robot, downward_at(p_head + offset_W - Vector3(0, 0, press)), 2.0) < 2e-3;
}

// The peg_in_hole cell with the gripper closed on the peg where it rests in its bore, grasped as
// the scenario's first grasp says; false when the approach or the grasp failed. X_WG: the grasp.
[[nodiscard]] inline bool grasp_peg_in_its_bore(SimulatedRobot& robot,
                                                const model::Assembly& assembly, Pose& X_WG) {
  const int peg = robot.truth().component_index("peg");
  X_WG = robot.truth().component_pose(peg) * assembly.component(1).grasps.front().X_CG;
  if (move_tcp(robot, X_WG * Pose(Eigen::Translation3d(0, 0, -0.05)), 3.0) >= 1e-3) return false;
  if (move_tcp(robot, X_WG, 2.0) >= 1e-3) return false;
  if (robot.command_tool(robot::tool_command(robot::ToolAction::kCloseGripper)) !=
      robot::CommandResult::kAccepted) {
    return false;
  }
  robot.run_for(0.5);
  return robot.truth().held_component() == peg;
}

}  // namespace maintbot::sim::test
