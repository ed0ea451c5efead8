// One trial split across two processes (issue 24, docs/ros2.md): the cell's half in
// `maintbot serve-cell` (the world drawn from the trial's seed, the simulated cell with its
// truth, the score against that truth) and the controller's half in `maintbot run --robot
// ros2:NS` (belief, plan and the whole task on a RobotInterface that reaches the cell, such as
// ros2::DdsRobot). The stages are the in-process trial's (trial_stages.hpp); only where the truth
// is read differs. The run's robot never sees the truth; the noise-model perception, a stand-in
// that reads the truth by definition, is drawn from the trial's seed in both processes.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "maintbot/experiments/trial.hpp"
#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::experiments {

// The cell's half of trial `options` of `prior`.
class CellTrial {
 public:
  // Throws InputError for what cannot cross the wire yet (rendered perception, injected faults,
  // obstacles, a journal).
  CellTrial(const model::Assembly& prior, const TrialOptions& options);
  ~CellTrial();
  CellTrial(const CellTrial&) = delete;
  CellTrial& operator=(const CellTrial&) = delete;

  // The simulated cell to serve, behind the safety monitor the in-process trial runs.
  [[nodiscard]] robot::RobotInterface& robot();
  // X_KT of every tool of the scenario, from the cell's layout.
  [[nodiscard]] const std::vector<Pose>& tool_offsets() const;
  // The cell's part of the record: perception against the truth, the final state of every
  // component, the safety monitor's record.
  [[nodiscard]] TrialRecord score() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// What the controller's half is given: the robot, the cell's tool offsets and the way to ask the
// cell for its part of the record when the run is over.
struct RemoteCell {
  robot::RobotInterface& robot;
  std::vector<Pose> tool_offsets_X_KT;
  std::function<TrialRecord()> score;
};

// The controller's half; the record as run_trial's, with the cell's part merged in. A DeviceError
// of the robot (the cell gone) ends the trial as a device failure; no score is asked for then.
// The trial guard (TrialOptions::guard) stands in front of the robot as in run_trial: a run
// without progress ends as a device failure, the cell's score still asked for.
[[nodiscard]] TrialRecord run_remote_trial(const model::Assembly& prior,
                                           const TrialOptions& options, const RemoteCell& cell);

// What a remote trial cannot do yet (empty: it can); both halves check it.
[[nodiscard]] std::string remote_trial_unsupported(const TrialOptions& options);

}  // namespace maintbot::experiments
