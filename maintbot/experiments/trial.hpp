// One trial of the paper's section VII on the simulated cell: randomize the world within the
// scenario's uncertainty, perceive, plan, decompose at run time and execute the disassembly and
// then the assembly through the interpreter, the switching controller and the simulator, and check
// that every component is back within tolerance.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/execution/transfer_planner.hpp"
#include "maintbot/experiments/faults.hpp"
#include "maintbot/experiments/trial_guard.hpp"
#include "maintbot/experiments/metrics.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/perception/localization.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::experiments {

// How the trial learns where things are: depth frames rendered from the wrist camera, a voxel
// map and ICP against the CAD prior (the default), or the ground truth with Gaussian noise (the
// stand-in used before perception existed; cheap, for tests of other stages).
enum class PerceptionMode { kRendered, kNoiseModel };

[[nodiscard]] std::string_view to_string(PerceptionMode mode);
// "rendered" or "noise_model"; throws InputError otherwise.
[[nodiscard]] PerceptionMode parse_perception_mode(std::string_view name);

struct TrialOptions {
  std::string profile = "fast";
  std::uint64_t seed = 1;
  int index = 0;
  std::string arm_mjcf;      // the arm's MJCF (robots/lwa4p/lwa4p.xml)
  double ft_noise = 0.3;     // N, σ per axis of the wrist F/T
  double pixel_noise = 0.5;  // px, σ of the point features
  PerceptionMode perception = PerceptionMode::kRendered;
  double depth_noise = 0.001;               // m, σ of the rendered depth (kRendered)
  double localization_noise = 0.001;        // m, σ per axis of the perceived work-piece position
  double localization_angle_noise = 0.005;  // rad, σ of the perceived yaw (both kNoiseModel)
  // Transfers between places: planned on the voxel map (kRendered; known boxes only with the
  // noise model) or straight joint-space lines.
  execution::TransferMethod transfers = execution::TransferMethod::kSampling;
  std::string variant;  // experiments::make_variant name; empty: the world is the prior's
  // Boxes standing in the world that no model knows (the perceived map is all that sees them).
  std::vector<execution::KnownBox> obstacles;
  bool execute = true;  // false: stop after perception and planning (the record says what)
  double position_tolerance = 0.002;  // m: a component is "back" within this of its place
  double angle_tolerance = 0.05;      // rad (axis direction only for cylinders)
  bool randomize = true;              // off: the world is exactly the CAD prior
  // Injected faults (issue 9, experiments/faults.hpp); missing_part makes the variant
  // "missing_part" unless another variant is set. Not journaled: a faulted trial cannot resume.
  std::vector<FaultSpec> faults;
  // Record the trial for its replay (issue 22): every body's pose at 30 Hz of simulated time and
  // the timeline of primitives, in TrialRecord::replay.
  bool record_replay = false;
  // The trial guard's limits (trial_guard.hpp): a stuck run ends as a device failure.
  TrialGuardLimits guard;
};

// The variant a trial runs in: options.variant, or missing_part when that fault is injected.
[[nodiscard]] std::string trial_variant(const TrialOptions& options);

// The world a trial runs in and what perception decided about it: drawn from its seed and
// perceived, or read back from a journal to rebuild the trial without perceiving again.
struct TrialWorld {
  Pose X_WA_true = Pose::Identity();  // where the work piece really is
  // Where localization puts it: the noise model's draw, or where the perceived base puts the
  // work piece (rendered; the prior's pose when the base was not found).
  Pose X_WA_perceived = Pose::Identity();
  // One per prior component: status and perceived pose, what the planner and the interpreter's
  // world state are built from. Empty before a rendered survey has run.
  std::vector<perception::Observation> observations;
  // How perception went (method, frames, coverage, motion and compute times); the per-component
  // errors against the simulator are left empty, the trial derives them.
  PerceptionRecord perception;
};
// The true pose and, with the noise model, the perceived one and its observations; a rendered
// trial perceives in run_trial (the survey needs the simulated cell).
[[nodiscard]] TrialWorld draw_trial_world(const model::Assembly& prior,
                                          const TrialOptions& options);

// The two interpreter runs of a trial: the task's stages (execution/task.hpp).
using TrialStage = execution::TaskStage;
using execution::to_string;  // of TrialStage

// What a trial is built from, known before its first skill primitive.
struct TrialStart {
  const TrialOptions& options;
  const TrialWorld& world;
  const planning::Plan& disassembly;
  double planning_time_ms;
};

// What carries over from one skill primitive to the next outside the interpreter.
struct TrialCheckpoint {
  std::string sim;  // sim::SimulatedRobot::snapshot() bytes
  execution::RobotExecutor::CarriedState executor;
  double sim_time_s = 0.0;
  std::vector<execution::PathQuery> paths;  // every transfer query so far, for the report
};

// The record keeper of a trial (the execution journal implements it). Every call returns only
// when what it was told is stored; a journal throws to stop a trial it cannot keep.
class TrialJournal {
 public:
  virtual ~TrialJournal() = default;
  virtual void begin(const TrialStart& start) = 0;
  virtual void primitive_started(TrialStage stage, const skills::ApStart& start) = 0;
  // After the world-state update, before the next primitive is decided.
  virtual void primitive_ended(TrialStage stage, const skills::ApRecord& record,
                               const skills::WorldState& world,
                               const TrialCheckpoint& checkpoint) = 0;
  // A resumed trial has replayed its journaled primitives and restored the cell; `world` is the
  // interpreter's state re-derived from them.
  virtual void resumed(const skills::WorldState& world) = 0;
  virtual void finished(const TrialRecord& record) = 0;
};

// One completed skill primitive of a journaled trial: what identifies it and what it returned.
struct JournaledPrimitive {
  TrialStage stage = TrialStage::kDisassembly;
  std::string name;
  skills::ApKind kind = skills::ApKind::kRoughPos;
  std::optional<std::size_t> component;
  std::size_t mp_index = 0;
  Pose X_WG = Pose::Identity();
  skills::ApResult result;
};

// Where a journaled trial left off.
struct TrialResume {
  TrialWorld world;
  double planning_time_ms = 0.0;
  std::vector<JournaledPrimitive> done;  // in the order they ran
  TrialCheckpoint checkpoint;            // after the last of `done`; unused when it is empty
};

// The rebuilt trial does not decide what the journal recorded (another build, scenario or
// options): resuming it would not continue the same run.
class ResumeError : public ScenarioError {
 public:
  using ScenarioError::ScenarioError;
};

// What run_trial reports when the observations put a component where its contacts cannot hold
// (perception::fuse's broken contacts, named with their components and angles): a planning
// outcome, not an exception. Empty when nothing is contradicted.
[[nodiscard]] std::string contradicted_contacts(
    const model::Assembly& prior, std::span<const perception::Observation> observations);

// Runs one trial; never throws for a task that fails (the record says why), only for bad input
// (and what `journal` throws). With `resume`, the trial is rebuilt in the recorded world, the
// interpreter is fed the recorded results of `done` (it decides the same primitives, checked),
// the cell and the executor are restored from the checkpoint and the run continues live from
// there; throws ResumeError when the rebuilt run departs from the record.
[[nodiscard]] TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options,
                                    TrialJournal* journal = nullptr,
                                    const TrialResume* resume = nullptr);

}  // namespace maintbot::experiments
