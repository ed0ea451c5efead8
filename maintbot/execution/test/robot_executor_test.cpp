// The RobotExecutor on the MuJoCo valve cell: tool changes and transfers through the switching
// controller, checked against the simulator's ground truth (sim::GroundTruth).
#include "maintbot/execution/robot_executor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maintbot/model/loader.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::execution {
namespace {

struct Cell {
  model::Assembly assembly;
  sim::CellDescription description;
  std::vector<Pose> X_KT;
};

Cell valve_cell() {
  Cell c{model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/valve/assembly.yaml"),
         {},
         {}};
  c.description =
      sim::build_cell(c.assembly, std::string(MAINTBOT_SOURCE_DIR) + "/robots/lwa4p/lwa4p.xml");
  for (const model::Tool& t : c.assembly.tools()) {
    for (const sim::ToolLayout& l : c.description.layout.tools) {
      if (l.name == t.name) c.X_KT.push_back(l.X_KT);
    }
  }
  return c;
}

skills::SkillPrimitive tool_change(bool get, std::size_t tool, const model::Assembly& a) {
  skills::SkillPrimitive ap;
  ap.kind = get ? skills::ApKind::kGetTool : skills::ApKind::kPutTool;
  ap.name = get ? "getTool" : "putTool";
  ap.hm.control = skills::all_axes(skills::ControlMode::kPos);
  ap.hm.X_WG = a.tools()[tool].X_WR;
  ap.tau = {tool, get ? skills::ToolCmd::kAttach : skills::ToolCmd::kDetach, 0.0, true, 0.0};
  ap.lambda.success = {{skills::PredicateKind::kToolDone, 2, 0.0, 0.0, 0.0}};
  ap.lambda.timeout = 40.0;
  return ap;
}

TEST(RobotExecutor, FetchesTheScrewdriverTransfersAboveTheScrewAndParksTheTool) {
  Cell cell = valve_cell();
  sim::SimulatedRobot robot(cell.description);
  RobotExecutor executor(cell.assembly, robot, make_profile("fast"), cell.X_KT);
  skills::WorldState world = skills::WorldState::nominal(cell.assembly, robot.tcp_pose());
  const std::size_t screwdriver = *cell.assembly.find_tool(model::ToolKind::kScrewdriver);

  // getTool: through the rack's approach point, coupled within the changer's tolerance.
  skills::ApResult r = executor.execute(tool_change(true, screwdriver, cell.assembly), world);
  ASSERT_EQ(r.outcome, skills::ApOutcome::kSuccess) << r.detail;
  EXPECT_EQ(r.mounted_tool, screwdriver);
  EXPECT_EQ(robot.tool_status().mounted_tool, "screwdriver");
  // The reported TCP is the screwdriver's tip in its rack slot, within 3 mm (the changer's pins).
  EXPECT_LT(translation_distance(r.X_WT, cell.assembly.tools()[screwdriver].X_WR), 0.003);
  EXPECT_GT(r.times.path, 0.0);
  EXPECT_GT(r.times.idle, 0.0);  // the coupling itself is non-productive time

  // roughPos above screw_1: from the rack (joint 1 at about 1.1 rad) to the work piece. The
  // straight Cartesian line would wind the last wrist joint into its ±120° limit; the transfer
  // runs in joint space and the tool's rotational symmetry picks a reachable orientation.
  const std::size_t screw = *cell.assembly.find_component("screw_1");
  skills::SkillPrimitive rough;
  rough.kind = skills::ApKind::kRoughPos;
  rough.name = "roughPos";
  rough.hm.control = skills::all_axes(skills::ControlMode::kPos);
  const Pose X_WG = cell.assembly.X_WC(screw) * cell.assembly.component(screw).grasps[0].X_CG;
  rough.hm.X_WG = X_WG;
  rough.hm.X_WG.translation().z() += 0.04;
  rough.lambda.success = {{skills::PredicateKind::kPoseReached, 2, 0.0, 5e-4, 0.01}};
  rough.lambda.timeout = 30.0;
  world.robot.X_WT = r.X_WT;
  world.robot.mounted_tool = r.mounted_tool;
  r = executor.execute(rough, world);
  ASSERT_EQ(r.outcome, skills::ApOutcome::kSuccess) << r.detail;
  // At the goal within the stop condition's 0.5 mm (position) — as the interpreter sees the TCP.
  EXPECT_LT(translation_distance(r.X_WT, rough.hm.X_WG), 5e-4);
  // The real tool axis points straight down at the screw (the symmetry turn is about it).
  EXPECT_GT(-robot.tcp_pose().linear().col(2).z(), std::cos(0.01));
  // Nothing was pushed: the screw is still in its thread where the model puts it.
  EXPECT_TRUE(robot.truth().thread_engaged(robot.truth().component_index("screw_1")));

  // putTool: back into the rack slot; the tool stays there within 1 mm.
  world.robot.X_WT = r.X_WT;
  r = executor.execute(tool_change(false, screwdriver, cell.assembly), world);
  ASSERT_EQ(r.outcome, skills::ApOutcome::kSuccess) << r.detail;
  EXPECT_FALSE(r.mounted_tool.has_value());
  robot.run_for(0.3);
  EXPECT_TRUE(robot.tool_status().mounted_tool.empty());
  // The parked tool's tip, read from the simulator (the flange has left it): in its slot.
  const Vector3 p_tip = robot.truth().site_pose("tool_screwdriver_tcp").translation();
  EXPECT_LT((p_tip - cell.assembly.tools()[screwdriver].X_WR.translation()).norm(), 0.001);
}

// A wrist turn about the tool axis the way its AP asks, beyond ±π (where its goal pose alone
// would read as the short way round), cut to the last joint's range less 0.1 rad.
skills::SkillPrimitive wrist_turn(const Pose& X_WT, double turn) {
  skills::SkillPrimitive ap;
  ap.kind = skills::ApKind::kProcess;
  ap.name = "rotate_back";
  ap.hm.frame = skills::TaskFrame::kTcp;
  ap.hm.control = skills::all_axes(skills::ControlMode::kPos);
  ap.hm.X_WG = rotated_about_own_z(X_WT, turn);
  ap.hm.turn = turn;
  ap.lambda.success = {{skills::PredicateKind::kPoseReached, 2, 0.0, 5e-4, 0.01}};
  ap.lambda.timeout = 20.0;
  return ap;
}

TEST(RobotExecutor, TurnsTheWristTheWayAskedBeyondPiAndStopsShortOfItsLimit) {
  Cell cell = valve_cell();
  sim::SimulatedRobot robot(cell.description);
  RobotExecutor executor(cell.assembly, robot, make_profile("fast"), cell.X_KT);
  const skills::WorldState world = skills::WorldState::nominal(cell.assembly, robot.tcp_pose());
  const robot::JointLimits& limits = robot.kinematics().limits();
  const Eigen::Index last = limits.lower.size() - 1;
  const double lowest = limits.lower(last) + 0.1;  // the LWA4p's wrist: ±2.094 rad
  const double highest = limits.upper(last) - 0.1;
  const auto q_last = [&] {
    robot::JointState joints;
    robot.read_joint_state(joints);
    return joints.q(last);
  };
  const auto turn = [&](double angle) {
    const skills::ApResult r = executor.execute(wrist_turn(robot.tcp_pose(), angle), world);
    EXPECT_EQ(r.outcome, skills::ApOutcome::kSuccess) << r.detail;
  };
  for (const double sign : {1.0, -1.0}) {
    // To one end of the range: asked for more, the turn stops 0.1 rad short of the limit.
    turn(-sign * 3.0);
    EXPECT_NEAR(q_last(), sign > 0 ? lowest : highest, 0.02);
    // 3.6 rad back the other way, through the goal a shortest-way reading would miss by 2π.
    const double q0 = q_last();
    turn(sign * 3.6);
    EXPECT_NEAR(q_last() - q0, sign * 3.6, 0.02);
    // Asked 3.6 rad more, it ends at the other end of the range.
    turn(sign * 3.6);
    EXPECT_NEAR(q_last(), sign > 0 ? highest : lowest, 0.02);
  }
  // The LWA4p's range less the margins bounds its gripper stroke below the friction grasp's 3 rad.
  EXPECT_NEAR(wrist_stroke(robot.kinematics()), std::min(highest - lowest, 3.0), 1e-9);
}

TEST(Profiles, PaperProfileUsesThePapersRatesAndGains) {
  const ExecutionProfile paper = make_profile("paper");
  EXPECT_DOUBLE_EQ(paper.control_period, 0.02);  // 50 Hz main controller
  EXPECT_DOUBLE_EQ(paper.controller.ibvs.gain, 0.125);
  EXPECT_DOUBLE_EQ(paper.controller.admittance.mass[2], 5.0);
  EXPECT_DOUBLE_EQ(paper.controller.admittance.damping[2], 250.0);
  EXPECT_DOUBLE_EQ(paper.controller.admittance.stiffness[2], 500.0);
  const ExecutionProfile fast = make_profile("fast");
  EXPECT_DOUBLE_EQ(fast.control_period, 0.001);  // 1 kHz
  EXPECT_THROW((void)make_profile("slow"), InputError);
}

// Peak and final force of eq. (15) on one axis pressing to F_des = 5 N against a spring k, with
// the lags of the simulated cell between command and force: the joint velocity loop (first order,
// 80 rad/s, SimConfig::velocity_bandwidth) and the F/T sensor's 150 Hz low-pass.
struct SpringResponse {
  double peak = 0.0;
  double final = 0.0;
};
SpringResponse press_against_spring(const control::AdmittanceParams& params, double period,
                                    double k) {
  control::AdmittanceController admittance;
  admittance.configure(params, period);
  constexpr double kFDes = 5.0, kBandwidth = 80.0, kSensorCutoff = 150.0, kDt = 1e-5;
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * kSensorCutoff * kDt);
  double x = 0.0, v = 0.0, sensed = 0.0, command = 0.0, next_update = 0.0;
  SpringResponse r;
  for (double t = 0.0; t < 6.0; t += kDt) {
    if (t >= next_update) {
      Wrench error = Wrench::Zero();
      error[0] = kFDes - sensed;
      command = admittance.update(error)[0];
      next_update += period;
    }
    v += kDt * kBandwidth * (command - v);
    x += kDt * v;
    sensed += alpha * (k * x - sensed);
    r.peak = std::max(r.peak, std::abs(k * x));
  }
  r.final = k * x;
  return r;
}

TEST(Profiles, HeldAxesStaySettledAgainstAStiffChainWhereTheFreeSpaceLawRings) {
  // A part held in a thread or a bore closes a chain of 2e4–3e5 N/m through the arm. Both
  // profiles' held-axis laws settle on F_des there; the fast profile's free-space law
  // (m = 1, d = 60, c = 200) grows (closed-loop poles in the right half plane from 2e4 N/m on).
  // The paper profile's held law is slow on the softest chain (a pole near −1/s at 2e4 N/m).
  for (const char* name : {"fast", "paper"}) {
    const ExecutionProfile p = make_profile(name);
    for (const double k : {2e4, 1e5, 3e5}) {
      const SpringResponse held = press_against_spring(p.held_admittance, p.control_period, k);
      EXPECT_NEAR(held.final, 5.0, 0.1) << name << " k " << k;
      EXPECT_LT(held.peak, 7.5) << name << " k " << k;
    }
  }
  const ExecutionProfile fast = make_profile("fast");
  EXPECT_GT(press_against_spring(fast.controller.admittance, fast.control_period, 1e5).peak, 50.0);
}

}  // namespace
}  // namespace maintbot::execution
