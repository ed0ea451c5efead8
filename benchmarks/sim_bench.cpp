// One control period (1 ms physics step with the PI-PI cascade, tool logic, F/T and the camera
// at its 20 Hz rate) of the full valve cell: arm, both tools in the rack, manifold, valve, two
// threaded screws and the retained hose. Issue 6 asks for under 50 us (20x real time).
#include <benchmark/benchmark.h>

#include <string>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace {

maintbot::sim::CellDescription valve_cell() {
  const auto assembly = maintbot::model::load_assembly(maintbot::data_dir() / "scenarios/valve/assembly.yaml");
  return maintbot::sim::build_cell(assembly, maintbot::sim::default_arm_mjcf_path());
}

void BM_SimStep_Valve(benchmark::State& state) {
  maintbot::sim::SimConfig config;
  config.initial_tool = "screwdriver";
  maintbot::sim::SimulatedRobot robot(valve_cell(), config);
  maintbot::robot::VectorX qd = maintbot::robot::VectorX::Zero(6);
  qd[0] = 0.05;  // keep the arm moving so the step is not a resting special case
  (void)robot.command_joint_velocity(qd);
  for (auto _ : state) {
    robot.step();
    benchmark::DoNotOptimize(robot.wrist_wrench());
  }
}
BENCHMARK(BM_SimStep_Valve)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
