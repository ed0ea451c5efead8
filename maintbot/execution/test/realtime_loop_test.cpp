// The whole execution loop's real-time contract (STYLE.md): over a complete task, take apart and
// put back, no control cycle of the RobotExecutor allocates. Counted from one observer call to
// the next within the same move (a move's set-up before its first cycle and its end after its
// last may allocate); the robot's own work (the simulator) is not the executor's and is not
// counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "maintbot/core/test/allocation_counter.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/robot/robot_decorator.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::execution {
namespace {

using maintbot::testing::g_allocations;
using maintbot::testing::g_counting;
using maintbot::testing::PauseCounting;

// The cell seen through a robot driver whose own calls are not counted: what is counted is what
// the executor does between them.
class UncountedRobot final : public robot::RobotDecorator {
 public:
  using RobotDecorator::RobotDecorator;

  void read_joint_state(robot::JointState& out) const override {
    const PauseCounting pause;
    RobotDecorator::read_joint_state(out);
  }
  bool read_camera(robot::CameraFrame& out) const override {
    const PauseCounting pause;
    return RobotDecorator::read_camera(out);
  }
  std::optional<robot::RgbdImage> capture_rgbd() override {
    const PauseCounting pause;
    return RobotDecorator::capture_rgbd();
  }
  robot::CommandResult command_joint_velocity(const robot::VectorX& qd) noexcept override {
    const PauseCounting pause;
    return RobotDecorator::command_joint_velocity(qd);
  }
  robot::CommandResult command_tool(const robot::ToolCommand& command) override {
    const PauseCounting pause;
    return RobotDecorator::command_tool(command);
  }
  robot::ToolStatus tool_status() const override {
    const PauseCounting pause;
    return RobotDecorator::tool_status();
  }
  void step() override {
    const PauseCounting pause;
    RobotDecorator::step();
  }
};

struct LoopCount {
  long cycles = 0;             // cycles after the first of their move
  long allocating_cycles = 0;  // of those, cycles that allocated
  long worst = 0;              // most allocations in one cycle
  long planned_paths = 0;      // transfers that ran on a planned, timed path
  bool success = false;
  std::string reason;
};

LoopCount run_counted(const std::string& scenario, std::uint64_t seed, bool planned_transfers) {
  const std::string root = MAINTBOT_SOURCE_DIR;
  const model::Assembly assembly =
      model::load_assembly(root + "/scenarios/" + scenario + "/assembly.yaml");
  const sim::CellDescription cell = sim::build_cell(assembly, root + "/robots/lwa4p/lwa4p.xml");
  sim::SimConfig config;
  config.seed = seed;  // the F/T and feature noise
  config.faults.force_torque.force_noise_n = 0.3;
  config.faults.camera.pixel_noise_px = 0.5;
  sim::SimulatedRobot sim_robot(cell, config);
  UncountedRobot robot(sim_robot);
  RunOptions options;
  options.profile = make_profile("fast");
  for (const model::Tool& t : assembly.tools()) {
    for (const sim::ToolLayout& l : cell.layout.tools) {
      if (l.name == t.name) options.tool_coupling_offsets.push_back(l.X_KT);
    }
  }
  const planning::TaskPlan plan = plan_task(assembly, {}, {});
  TaskRun run(assembly, plan, robot, options);
  std::shared_ptr<TransferPlanner> transfers;
  if (planned_transfers) {
    // Collision-free joint paths around the known boxes (no voxel map), tracked on their timing.
    TransferPlannerOptions transfer_options;
    transfer_options.path.seed = seed;
    transfers = std::make_shared<TransferPlanner>(
        sim::load_arm_kinematics(root + "/robots/lwa4p/lwa4p.xml"), nullptr, transfer_options);
    run.executor().set_transfer_planner(transfers);
  }
  LoopCount count;
  std::uint64_t last_move = 0;
  run.executor().set_observer([&](const CycleSample& sample) {
    const long n = g_allocations.exchange(0);
    if (sample.move == last_move) {
      ++count.cycles;
      if (n > 0) ++count.allocating_cycles;
      count.worst = std::max(count.worst, n);
    }
    last_move = sample.move;
  });
  g_allocations = 0;
  g_counting = true;
  const TaskResult result = run.run();
  g_counting = false;
  count.success = result.success;
  if (transfers) {
    for (const PathQuery& q : transfers->queries()) count.planned_paths += q.success ? 1 : 0;
  }
  count.reason = result.reason;
  return count;
}

TEST(RealtimeLoop, AWholeTaskRunsEveryControlCycleWithoutAllocating) {
  // The peg out of its bore and back in (transfers, tool changes, the compliant pull and
  // insertion, visual servoing), on two noise seeds: straight joint-space transfers on the first,
  // planned and timed paths on the second.
  for (const std::uint64_t seed : {1u, 2u}) {
    const LoopCount count = run_counted("peg_in_hole", seed, seed == 2);
    ASSERT_TRUE(count.success) << "seed " << seed << ": " << count.reason;
    // About 40 s of a 1 kHz loop: tens of thousands of cycles were watched.
    EXPECT_GT(count.cycles, 20000) << "seed " << seed;
    if (seed == 2) {
      EXPECT_GE(count.planned_paths, 4);  // to the rack, the peg, storage and back
    }
    EXPECT_EQ(count.allocating_cycles, 0)
        << "seed " << seed << ": up to " << count.worst << " allocations in one cycle";
  }
}

}  // namespace
}  // namespace maintbot::execution
