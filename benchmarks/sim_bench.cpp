// One control period (1 ms physics step with the PI-PI cascade, tool logic, F/T and the camera
// at its 20 Hz rate) of the cell, in free space and in the two contact-rich states of the tasks:
// a screw turning on the engaged bit and a peg sliding in its bore. Issue 6 asks for under 50 us
// (20x real time); issue 21 for the figure under real load, not only in free space.
#include <benchmark/benchmark.h>

#include <numbers>
#include <string>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"
#include "maintbot/sim/test/sim_test_support.hpp"

namespace {

namespace sim = maintbot::sim;
namespace robot = maintbot::robot;
using maintbot::Pose;
using maintbot::Twist;
using maintbot::Vector3;

sim::CellDescription valve_cell() {
  const auto assembly = maintbot::model::load_assembly(maintbot::data_dir() / "scenarios/valve/assembly.yaml");
  return sim::build_cell(assembly, sim::default_arm_mjcf_path());
}

void BM_SimStep_Valve(benchmark::State& state) {
  sim::SimConfig config;
  config.initial_tool = "screwdriver";
  sim::SimulatedRobot robot(valve_cell(), config);
  robot::VectorX qd = robot::VectorX::Zero(6);
  qd[0] = 0.05;  // keep the arm moving so the step is not a resting special case
  (void)robot.command_joint_velocity(qd);
  for (auto _ : state) {
    robot.step();
    benchmark::DoNotOptimize(robot.wrist_wrench());
  }
}
BENCHMARK(BM_SimStep_Valve)->Unit(benchmark::kMicrosecond);

// Two turns one way, then two back, so the screw never runs out of its thread or onto its seat.
robot::ToolCommand turn(robot::TurnDirection direction) {
  robot::ToolCommand command = robot::tool_command(robot::ToolAction::kTurn);
  command.direction = direction;
  command.speed_rad_s = 6.0;
  command.torque_limit_nm = 3.0;
  command.angle_rad = 4.0 * std::numbers::pi;
  return command;
}

// The screwdriver's bit engaged in screw_1's head (pressed 2 mm in), the spindle turning the
// screw in its thread: bit, head and thread contacts and the thread coupling all active.
void BM_SimStep_ValveScrewTurning(benchmark::State& state) {
  sim::SimulatedRobot robot = sim::test::valve_with_screwdriver();
  const int screw = robot.truth().component_index("screw_1");
  if (!sim::test::put_bit_on_head(robot, screw, 0.002, Vector3::Zero())) {
    state.SkipWithError("the bit did not reach screw_1's head");
    return;
  }
  robot::TurnDirection direction = robot::TurnDirection::kLoosen;
  (void)robot.command_tool(turn(direction));
  long turning_steps = 0;
  long steps = 0;
  for (auto _ : state) {
    robot.step();
    benchmark::DoNotOptimize(robot.wrist_wrench());
    if (++steps % 64 != 0) continue;
    const robot::ToolStatus status = robot.tool_status();
    if (status.activity == robot::ToolActivity::kBusy && status.bit_engaged) {
      turning_steps += 64;
    } else if (status.activity != robot::ToolActivity::kBusy) {
      direction = direction == robot::TurnDirection::kLoosen ? robot::TurnDirection::kTighten
                                                             : robot::TurnDirection::kLoosen;
      (void)robot.command_tool(turn(direction));
    }
  }
  // Share of the timed steps with the bit engaged and turning, and that the thread still holds.
  state.counters["engaged_turning"] = steps > 0 ? static_cast<double>(turning_steps) / steps : 0.0;
  state.counters["thread_engaged"] = robot.truth().thread_engaged(screw) ? 1.0 : 0.0;
}
BENCHMARK(BM_SimStep_ValveScrewTurning)->Unit(benchmark::kMicrosecond);

// The gripper closed on the peg in its bore (0.4 mm diametral clearance), the arm stroking it
// 5 mm up and back down at 10 mm/s: finger, wall and floor contacts active.
void BM_SimStep_PegInBore(benchmark::State& state) {
  const maintbot::model::Assembly assembly = sim::test::scenario("peg_in_hole");
  sim::SimConfig config;
  config.initial_tool = "gripper";
  sim::SimulatedRobot robot(sim::build_cell(assembly, sim::default_arm_mjcf_path()), config);
  Pose X_WG;
  if (!sim::test::grasp_peg_in_its_bore(robot, assembly, X_WG)) {
    state.SkipWithError("the gripper did not take the peg");
    return;
  }
  const int peg = robot.truth().component_index("peg");
  const double z0 = robot.truth().component_pose(peg).translation().z();
  constexpr long kStrokeSteps = 500;  // 0.5 s at 1 kHz
  Twist up = Twist::Zero();
  up(2) = 0.01;
  long steps = 0;
  for (auto _ : state) {
    if (steps % kStrokeSteps == 0) {
      sim::test::command_tcp_twist(robot, (steps / kStrokeSteps) % 2 == 0 ? up : Twist(-up));
    }
    robot.step();
    benchmark::DoNotOptimize(robot.wrist_wrench());
    ++steps;
  }
  state.counters["peg_held"] = robot.truth().held_component() == peg ? 1.0 : 0.0;
  state.counters["lift_at_end_mm"] =
      1e3 * (robot.truth().component_pose(peg).translation().z() - z0);
}
BENCHMARK(BM_SimStep_PegInBore)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
