// The metrics of the paper's section VII-A (Table II): execution time and its split by control
// mode, the number of manipulation primitives, the success rate and the failures by type.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/skills/executor.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::experiments {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n − 1), 0 for a single value
};

[[nodiscard]] MeanStd mean_std(const std::vector<double>& values);

// One fault or failure seen during a trial, with what was done about it.
struct FailureEvent {
  std::string component;
  std::string cause;   // planning | sense_and_control | device
  std::string signal;  // what the executor observed
  std::string detail;
  std::string recovery;
  double t = 0.0;  // s since the trial started
};

struct ComponentCheck {
  std::string component;
  double position_error = 0.0;  // m, final pose vs. the assembled target
  double angle_error = 0.0;     // rad
  bool within_tolerance = false;
  // Where it applies: a screwed component engaged in its thread down to its seat, a retained one
  // (a hose) latched. Unset for the rest.
  std::optional<bool> fastened;
};

// What perception made of one component, against the simulator's ground truth.
struct ComponentPerception {
  std::string component;
  std::string status;           // present | displaced | absent | unobserved (perception's call)
  bool in_world = true;         // false: the component is really not there
  double position_error = 0.0;  // m, perceived vs. true pose (0 when not in the world)
  double angle_error = 0.0;     // rad (axis direction only for cylinders)
};

// One re-localization during the run (issue 17): the executor's side trip to views of a
// component and what perception found in them.
struct LookRecord {
  double t = 0.0;  // s since execution started
  std::string component;
  std::string reason;          // features_lost | grasp_lost | look_again
  int frames = 0;              // RGB-D frames taken (0: the previous look's frames served)
  double motion_time_s = 0.0;  // robot time of the side trip (also counted in t_path)
  double compute_ms = 0.0;     // wall time of the localization
  std::string status;          // present | displaced | absent | unobserved | no view
  double inlier_fraction = 0.0;
};

struct PerceptionRecord {
  std::string method;            // rendered | noise_model
  int frames = 0;                // depth frames taken (rendered)
  double coverage = 0.0;         // known fraction of the work area's voxels
  double motion_time_s = 0.0;    // robot time moving between views (also counted in t_path)
  double compute_ms = 0.0;       // wall time: rendering, voxel map, view choice, localization
  double localization_ms = 0.0;  // of which ICP and fit tests
  // Worst over the removable components in the world that perception found (the base is
  // listed but left out: its sides meet the table, docs/perception.md).
  double max_position_error = 0.0;
  double max_angle_error = 0.0;
  std::vector<ComponentPerception> components;
  std::vector<LookRecord> looks;  // the run's re-localizations
};

// Path planning of the transfers (rough positioning).
struct PathRecord {
  std::string method;  // rrt_connect | global_search | straight
  int queries = 0;
  int failures = 0;        // queries that found no path (moved in a straight line instead)
  double t_plan_ms = 0.0;  // all queries
  std::vector<double> query_ms;
};

// The kinematic lower bound of the trial's task (issue 21, lower_bound.hpp): the least time the
// arm and the cell allow for the program the trial's plan decomposes into, by control mode.
struct LowerBoundRecord {
  double t = 0.0;           // s, all of it (0: not computed)
  skills::ModeTimes times;  // motions, servo frames, contact strokes and turns, tool commands
  double survey_s = 0.0;    // the survey's frames at the camera rate (in times.idle too)
  int ik_misses = 0;        // motions the IK could not reach, charged nothing
};

// One injected fault (issue 9): what was injected, what saw it, how it was classified, what
// the run did about it and how that ended.
struct FaultRecord {
  std::string fault;           // stuck_screw | cam_out | grasp_slip | ft_spikes | frame_drops |
                               // localization_error | missing_part | stale_sensor
  std::string expected_class;  // planning | sense_and_control | device (the fault's own class)
  std::string target;          // the component it was injected on, if any
  std::string injected;        // what was injected
  double t_injected = -1.0;    // s since execution started (0: before it, at perception); -1: never
  bool detected = false;
  std::string detected_by;   // the stop condition or monitor that saw it
  double t_detected = -1.0;  // s since execution started; -1 when not detected
  std::string cause;         // how the run classified it (planning | sense_and_control | device)
  std::string recovery;      // what the run did about it
  // not_applicable | not_triggered | tolerated (no failure came of it) | recovered |
  // explained_failure (cannot be recovered; the report names it and why) | failed
  std::string outcome;
  std::string explanation;
};

// The safety invariants over every simulated cycle of a trial's execution
// (control::SafetyMonitor).
struct SafetyRecord {
  std::int64_t cycles = 0;
  std::int64_t contact_force = 0;  // cycles in breach, per invariant
  std::int64_t joint_position = 0;
  std::int64_t joint_velocity = 0;
  std::int64_t non_finite_command = 0;
  std::int64_t stale_not_stopped = 0;
  double peak_contact_force = 0.0;   // N
  double max_velocity_ratio = 0.0;   // |qd| / limit, worst joint and cycle
  double min_position_margin = 0.0;  // rad to the nearest joint limit
  int stale_episodes = 0;
  double longest_stop_s = 0.0;
  std::string first_violation;  // empty when none
  [[nodiscard]] std::int64_t violations() const {
    return contact_force + joint_position + joint_velocity + non_finite_command + stale_not_stopped;
  }
};

struct TrialReplay;  // trial_replay.hpp

struct TrialRecord {
  int index = 0;
  std::uint64_t seed = 0;
  bool success = false;
  std::string failure_cause;  // empty on success, else planning | sense_and_control | device
  std::string reason;
  skills::ModeTimes times;  // t_path, t_vsc, t_ftc, t_n (t_n with t_compute in it)
  double t_exe = 0.0;       // s, all of them
  // s, the wall time the robot stands still computing (issue 17): task planning and replanning,
  // the survey's perception (rendering, map, views, localization), the looks' view choice, frames
  // and localization, the path queries. Inside t_n and t_exe; the
  // one wall-time figure there (the rest is the robot's clock), so checks of determinism compare
  // t_exe − t_compute (report::without_wall_times).
  double t_compute = 0.0;
  LowerBoundRecord lower_bound;
  int mp_count = 0;  // |MP| executed (disassembly + assembly)
  int ap_count = 0;  // skill primitives executed
  double planning_time_ms = 0.0;
  double replanning_ms = 0.0;  // the replans during the run
  double wall_time_s = 0.0;  // how long the trial took to simulate
  // Of a trial that executed: the cell's simulated seconds (survey and task) and the wall time
  // and frames of RGB-D rendering in it (not in report.json: benchmark figures).
  double sim_time_s = 0.0;
  double render_wall_s = 0.0;
  int frames_rendered = 0;
  std::string variant;            // the world's deviation from the prior, if any
  std::vector<std::string> plan;  // components in the disassembly plan's order
  PerceptionRecord perception;
  PathRecord paths;
  std::vector<FailureEvent> events;
  std::vector<ComponentCheck> final_state;
  std::vector<FaultRecord> faults;  // issue 9: one per injected fault
  SafetyRecord safety;
  std::int64_t ft_spikes_rejected = 0;   // samples the F/T spike filter kept out
  std::vector<std::string> not_removed;  // disassembly: components left in place, and why
  // What the replay viewer and the video show (issue 22), when the trial was recorded; not part
  // of report.json (report::write_replay writes it beside the report).
  std::shared_ptr<const TrialReplay> replay;
};

struct ScenarioMetrics {
  std::string name;
  std::string fault = "none";  // the fault class injected in its trials (fault_label)
  MeanStd t_exe, t_path, t_vsc, t_ftc, t_n;
  MeanStd t_compute;  // of t_n
  MeanStd t_lower_bound;  // over the trials that computed one
  int mp_count = 0;
  double success_rate = 0.0;
  int failures_planning = 0;
  int failures_sense_and_control = 0;
  int failures_device = 0;
  std::vector<TrialRecord> trials;
};

// Aggregates the trials of one scenario (mean and standard deviation over all trials, as the
// paper's Table II).
[[nodiscard]] ScenarioMetrics aggregate(std::string name, std::vector<TrialRecord> trials);

// One row of the fault campaign (issue 9): a scenario's trials under one fault class against the
// same scenario's fault-free trials with the same seeds.
struct FaultSummary {
  std::string scenario;
  std::string fault;
  std::string expected_class;
  int trials = 0;
  double success_rate = 0.0;
  double baseline_success_rate = -1.0;  // -1: no fault-free run in the campaign
  // Trials by how their fault ended (FaultRecord::outcome).
  int recovered = 0, tolerated = 0, explained_failures = 0, failed = 0, not_triggered = 0,
      not_applicable = 0;
  int detected = 0;
  double mean_detection_latency_s = 0.0;  // t_detected - t_injected over the detected ones
  std::int64_t safety_violations = 0;     // over the trials, every invariant
  // Handled correctly: recovered, tolerated (and the task done) or an explained failure.
  [[nodiscard]] double handled_rate() const {
    const int n = trials - not_applicable - not_triggered;
    return n > 0 ? static_cast<double>(recovered + tolerated + explained_failures) / n : 0.0;
  }
};

// The fault rows of a set of scenario metrics (those whose fault is not "none"); each against the
// "none" metrics of the same scenario when there are some.
[[nodiscard]] std::vector<FaultSummary> summarize_faults(const std::vector<ScenarioMetrics>& runs);

// Table II of the paper, for side-by-side reporting.
struct PaperRow {
  const char* scenario;
  const char* label;
  double t_exe, t_path, t_vsc, t_ftc, t_n, sigma_exe;
  int mp_count;
  double success_rate;
};
inline constexpr PaperRow kPaperTableII[] = {
    {"peg_in_hole", "peg in hole", 271.456, 96.338, 14.876, 137.145, 23.097, 14.116, 4, 0.8},
    {"panel", "panel assembly", 466.574, 321.079, 21.926, 93.632, 29.937, 8.770, 10, 0.8},
    {"cooling_lubricant", "cooling lubricant", 505.517, 448.965, 5.369, 31.125, 20.057, 3.326, 2,
     1.0},
    {"valve", "valve assembly", 544.385, 363.753, 35.473, 107.796, 37.362, 6.264, 12, 0.8},
};

[[nodiscard]] const PaperRow* paper_row(const std::string& scenario);

}  // namespace maintbot::experiments
