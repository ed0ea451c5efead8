// Inside the experiments module only (it names sim types): the stages of one trial and what they
// share. run_trial (trial.cpp) runs them in order: world, cell, survey, belief, plan, faults,
// run, score; a stage that ends the trial says why in the record.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "maintbot/execution/profile.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/experiments/fault_setup.hpp"
#include "maintbot/experiments/lower_bound.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/experiments/trial_replay.hpp"
#include "maintbot/motion/arm_geometry.hpp"
#include "maintbot/perception/voxel_map.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/robot/kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/fault_injection.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::experiments::internal {

// Position and angle between two poses of a component (a cylinder's axis direction only: its
// turn about the axis is neither observable nor relevant).
[[nodiscard]] std::pair<double, double> component_error(const model::Shape& shape, const Pose& X_a,
                                                        const Pose& X_b);

struct TrialContext {
  TrialContext(const model::Assembly& prior_, const TrialOptions& options_)
      : prior(prior_), options(options_) {}

  const model::Assembly& prior;
  const TrialOptions& options;
  TrialRecord record;
  TrialWorld world;

  // Cell: the real assembly (the drawn pose and the variant), the cell built from it, the robot.
  std::optional<model::Assembly> truth;
  sim::CellDescription cell;
  sim::SimConfig config;
  std::unique_ptr<sim::SimulatedRobot> robot;
  // The robot the run drives: the simulated one here, or one reaching a cell in another process
  // (remote_trial.hpp), where `robot` stays empty.
  robot::RobotInterface* arm = nullptr;
  std::optional<robot::SerialChain> chain;
  std::vector<motion::LinkShape> link_shapes;  // the arm's collision shapes, for path planning
  execution::ExecutionProfile profile;
  std::vector<Pose> X_KT;  // per tool of the prior, from the cell's layout

  // Survey: the voxel map and, per component perception found, its error against the truth
  // (a re-localization repeats it on the pose of the moment).
  std::shared_ptr<perception::VoxelMap> map;
  std::vector<std::optional<std::pair<Vector3, Rotation>>> perception_error;

  // Belief: the interpreter's world state and what the planner is told was seen.
  std::optional<skills::WorldState> belief;
  planning::Observations seen;
  planning::PlannerOptions planner;
};

// The arm the run plans for, read once from options.arm_mjcf: its chain and its link shapes.
void load_arm(TrialContext& t);

// Cell: builds the real world and the simulated robot in it.
void build_cell(TrialContext& t);

// Survey: rendered views build the map and localize the components (a resumed trial takes the
// views again but keeps what the journal says perception decided); then perception is scored
// against the truth. False: the trial ended here.
[[nodiscard]] bool survey_and_score(TrialContext& t, bool resumed);

// Belief: the world state and the planner's observations from what was perceived. False: the
// observations contradict the model (the record says where).
[[nodiscard]] bool form_belief(TrialContext& t, bool resumed);

// Re-localization after a lost servo or grasp and on look_again: the executor's own looks
// (rendered views, the survey's depth noise, seeded by the trial).
[[nodiscard]] execution::RobotExecutor::RelocalizationOptions relocalization_options(
    const TrialContext& t);

// Planned transfers on the survey's map (null for straight transfers).
[[nodiscard]] std::shared_ptr<execution::TransferPlanner> transfer_planner(TrialContext& t);

// Plan: the record's component order from the plan; false (a planning failure recorded, with
// what blocks) when the plan is not complete.
[[nodiscard]] bool record_plan(const model::Assembly& prior, const planning::TaskPlan& plan,
                               TrialRecord& record);

// Run: the task's options from the trial (profile, tool offsets, planner, what was observed, the
// belief).
[[nodiscard]] execution::RunOptions task_options(const TrialContext& t);

// Score, before the run moves the arm: the kinematic lower bound of the planned task
// (lower_bound.hpp) from where `robot` stands, with the survey's frames.
[[nodiscard]] LowerBoundRecord bound_task(const TrialContext& t, const planning::TaskPlan& plan,
                                          robot::RobotInterface& robot);

// The interpreter's failures of a run as the record's events.
void add_events(const model::Assembly& a, const skills::RunResult& run, TrialRecord& record);

// The safety monitor's limits from the trial's profile.
[[nodiscard]] control::SafetyMonitorLimits monitor_limits(const TrialContext& t);

// Score, where the truth is: every component's final pose against the real assembly.
[[nodiscard]] std::vector<ComponentCheck> check_final_state(const TrialContext& t);

// Score: the timings and path queries, and success from the run and `final_state`.
void score_run(TrialContext& t, const execution::TaskResult& run,
               const execution::TransferPlanner* transfers, double perception_motion_s,
               std::vector<ComponentCheck> final_state);

// Score: the wall time the robot stood still computing (TrialRecord::t_compute), charged into
// t_n and t_exe once the run's looks and path queries are in `record`.
void charge_compute(TrialRecord& record, double replanning_ms);

// Score: what the safety monitor saw (its first violation timed from t_exec0).
[[nodiscard]] SafetyRecord safety_record(const control::SafetyReport& safety, double t_exec0);

// Score: what the faults did and what the safety monitor saw.
void score_faults(TrialContext& t, const execution::TaskResult& run, FaultSetup& faults,
                  const sim::FaultInjectingRobot& monitored,
                  const execution::RobotExecutor& executor, const planning::TaskPlan& plan,
                  double t_exec0);

}  // namespace maintbot::experiments::internal
