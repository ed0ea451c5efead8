// A maintenance task as a library call (issue 16): plan on the relational model and what
// perception saw, decompose the plan at run time into skill primitives (skills::Interpreter) and
// run them on any robot::RobotInterface through the RobotExecutor; take the assembly apart and,
// by default, put back what came out. The trial runner and the CLI go through it; a user's own
// robot driver needs nothing else.
//
//   const planning::TaskPlan plan = execution::plan_task(assembly, {}, {});
//   execution::TaskRun run(assembly, plan, my_robot, options);
//   const execution::TaskResult result = run.run();
//
// or, in one call, execution::run_task(assembly, my_robot, options).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/execution/profile.hpp"
#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::execution {

enum class TaskStage { kDisassembly, kAssembly };
[[nodiscard]] std::string_view to_string(TaskStage stage);

struct RunOptions {
  ExecutionProfile profile = make_profile("fast");
  // Per tool of the assembly, its TCP in the coupling frame (X_KT): where the flange takes it
  // from its rack (the cell's calibration).
  std::vector<Pose> tool_coupling_offsets;
  planning::PlannerOptions planner;
  planning::Observations observed;  // what perception saw; empty: the model stands
  // The interpreter's belief at the start; default: the model's poses, the robot where it is.
  std::optional<skills::WorldState> world;
  bool put_back = true;  // assemble again what the disassembly took out
  // Hooks: when a stage starts, and per skill primitive of each stage (journal, replay).
  std::function<void(TaskStage)> stage_started;
  skills::ApObserver disassembly_observer;
  skills::ApObserver assembly_observer;
};

struct TaskResult {
  bool success = false;  // both stages done
  std::string reason;    // which stage failed and why
  skills::RunResult disassembly;
  skills::RunResult assembly;
  planning::Plan removed;  // the steps whose component came out (the assembly is its inverse)
  skills::ModeTimes times;
  int mp_count = 0;  // manipulation primitives run (both stages)
  int ap_count = 0;  // skill primitives run
  double replanning_ms = 0.0;  // wall time of the replans during the run (issue 17: t_compute)
};

// Plans the disassembly (and its assembly) on `assembly` with what perception saw.
[[nodiscard]] planning::TaskPlan plan_task(const model::Assembly& assembly,
                                           const planning::Observations& observed,
                                           const planning::PlannerOptions& options);

// The model the interpreter works on: the prior with each displaced component where perception
// found it and what sits in it axially (a screw in its bore, a hose in its port, found present)
// moved with it, so assembly puts each part back where it was found.
[[nodiscard]] model::Assembly model_as_found(const model::Assembly& prior,
                                             const planning::Observations& observed);

// One run of a planned task on a robot. Construct, configure the executor (re-localization,
// planned transfers) and the belief, then run() once.
class TaskRun {
 public:
  // `assembly`, `plan` and `robot` outlive this.
  TaskRun(const model::Assembly& assembly, const planning::TaskPlan& plan,
          robot::RobotInterface& robot, RunOptions options);

  [[nodiscard]] RobotExecutor& executor() { return executor_; }
  [[nodiscard]] skills::WorldState& world() { return world_; }
  // The options' profile with what the robot told: its home pose, the camera in each tool's TCP.
  [[nodiscard]] const ExecutionProfile& profile() const { return executor_.profile(); }
  // Replaces the options' hooks (observers that need executor(), such as a journal's).
  void set_observers(skills::ApObserver disassembly, skills::ApObserver assembly,
                     std::function<void(TaskStage)> stage_started = {});

  // Runs the disassembly, then (put_back) the assembly of what came out. `through`: an executor
  // that stands in front of executor() (a journal's replay), null to use it directly.
  [[nodiscard]] TaskResult run(skills::Executor* through = nullptr);

 private:
  const model::Assembly& assembly_;
  const planning::TaskPlan& plan_;
  RunOptions options_;
  RobotExecutor executor_;
  skills::WorldState world_;
  bool ran_ = false;
};

// plan_task and TaskRun in one call; a plan that does not take the assembly apart ends with
// success false and the planner's blockage as the reason, before the robot moves.
[[nodiscard]] TaskResult run_task(const model::Assembly& assembly, robot::RobotInterface& robot,
                                  RunOptions options);

}  // namespace maintbot::execution
