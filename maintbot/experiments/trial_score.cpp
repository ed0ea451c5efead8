// The last stage of a trial: what the run achieved against the simulator's truth, what the
// faults did and what the safety monitor saw (trial_stages.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <tuple>

#include "maintbot/experiments/trial_stages.hpp"

namespace maintbot::experiments::internal {
namespace {

// A screw counts as down on its seat when its thread has this little left to turn in.
constexpr double kSeatTolerance = 0.0005;  // m

// Whether component `c` of the assembly in the cell is fastened as the model has it: a part
// screwed into another engaged in its thread down to its seat, a part a retaining contact
// latches (a hose in its port, a retaining ring on its shaft) latched; nullopt for a part
// neither screwed nor retained.
std::optional<bool> fastened(const model::Assembly& assembly, std::size_t c,
                             const sim::GroundTruth& truth) {
  const model::Component& component = assembly.component(c);
  const int index = truth.component_index(component.name);
  for (const std::size_t k : assembly.contacts_of(c)) {
    const model::Contact& contact = assembly.contact(k);
    if (contact.type == model::ContactType::kScrewed &&
        assembly.component(contact.other(c)).is_base()) {
      return truth.thread_engaged(index) && truth.thread_travel_m(index) <= kSeatTolerance;
    }
    if (assembly.latched_part(k) == c) return truth.retained(index);
  }
  return std::nullopt;
}

}  // namespace

std::vector<ComponentCheck> check_final_state(const TrialContext& t) {
  const sim::GroundTruth& truth = t.robot->truth();
  std::vector<ComponentCheck> checks;
  for (std::size_t i = 0; i < t.prior.components().size(); ++i) {
    const model::Component& c = t.prior.component(i);
    const std::optional<std::size_t> in_world = t.truth->find_component(c.name);
    if (c.is_base() || !in_world) continue;  // what is not there cannot come back
    ComponentCheck check;
    check.component = c.name;
    const Pose X_true = truth.component_pose(truth.component_index(c.name));
    std::tie(check.position_error, check.angle_error) =
        component_error(c.shape, X_true, t.truth->X_WC(*in_world));
    check.within_tolerance = check.position_error <= t.options.position_tolerance &&
                             check.angle_error <= t.options.angle_tolerance;
    check.fastened = fastened(*t.truth, *in_world, truth);
    checks.push_back(check);
  }
  return checks;
}

void charge_compute(TrialRecord& record, double replanning_ms) {
  record.replanning_ms = replanning_ms;
  double ms = record.planning_time_ms + replanning_ms + record.perception.compute_ms +
              record.paths.t_plan_ms;
  for (const LookRecord& l : record.perception.looks) ms += l.compute_ms;
  record.t_compute = ms / 1000.0;
  record.times.idle += record.t_compute;
  record.t_exe += record.t_compute;
}

LowerBoundRecord bound_task(const TrialContext& t, const planning::TaskPlan& plan,
                            robot::RobotInterface& robot) {
  return task_lower_bound(t.prior, plan, robot, task_options(t), t.record.perception.frames);
}

void score_run(TrialContext& t, const execution::TaskResult& run,
               const execution::TransferPlanner* transfers, double perception_motion_s,
               std::vector<ComponentCheck> final_state) {
  TrialRecord& record = t.record;
  record.times = run.times;
  record.times.path += perception_motion_s;  // moving between views is position-controlled
  record.t_exe = record.times.total();
  record.mp_count = run.mp_count;
  record.ap_count = run.ap_count;
  if (transfers != nullptr) {
    record.paths.method = std::string(execution::to_string(t.options.transfers));
    for (const execution::PathQuery& q : transfers->queries()) {
      ++record.paths.queries;
      if (!q.success) ++record.paths.failures;
      record.paths.t_plan_ms += q.planning_time_ms;
      record.paths.query_ms.push_back(q.planning_time_ms);
    }
  } else {
    record.paths.method = "straight";
  }

  const bool all_back =
      std::all_of(final_state.begin(), final_state.end(), [](const ComponentCheck& c) {
        return c.within_tolerance && c.fastened.value_or(true);
      });
  record.final_state = std::move(final_state);
  record.success = run.success && all_back;
  if (!record.success) {
    const auto first_cause = [&](const skills::RunResult& r) -> std::string {
      for (const skills::FailureRecord& f : r.failures) {
        if (f.cause != skills::FailureCause::kNone) return std::string(skills::to_string(f.cause));
      }
      return {};
    };
    record.failure_cause = first_cause(run.disassembly);
    if (record.failure_cause.empty()) record.failure_cause = first_cause(run.assembly);
    if (record.failure_cause.empty()) record.failure_cause = "sense_and_control";
    if (!run.success) {
      record.reason = run.reason;
    } else {
      const bool loose = std::any_of(
          record.final_state.begin(), record.final_state.end(),
          [](const ComponentCheck& c) { return c.within_tolerance && !c.fastened.value_or(true); });
      record.reason = loose ? "a component is back but not fastened (screwed down or latched)"
                            : "a component is not back within tolerance";
    }
  }
}

SafetyRecord safety_record(const control::SafetyReport& safety, double t_exec0) {
  SafetyRecord record;
  record.cycles = safety.cycles;
  using Inv = control::SafetyInvariant;
  const auto count = [&](Inv i) { return safety.violations[static_cast<std::size_t>(i)]; };
  record.contact_force = count(Inv::kContactForce);
  record.joint_position = count(Inv::kJointPosition);
  record.joint_velocity = count(Inv::kJointVelocity);
  record.non_finite_command = count(Inv::kNonFiniteCommand);
  record.stale_not_stopped = count(Inv::kStaleNotStopped);
  record.peak_contact_force = safety.peak_contact_force;
  record.max_velocity_ratio = safety.max_velocity_ratio;
  record.min_position_margin = safety.min_position_margin;
  record.stale_episodes = safety.stale_episodes;
  record.longest_stop_s = safety.longest_stop_s;
  if (safety.has_violation) {
    const control::SafetyViolation& v = safety.first;
    record.first_violation = fmt::format(
        "{} at {:.3f} s{}: {:.3f} against {:.3f}", control::to_string(v.invariant), v.t - t_exec0,
        v.joint >= 0 ? fmt::format(" (joint {})", v.joint + 1) : "", v.value, v.limit);
  }
  return record;
}

void score_faults(TrialContext& t, const execution::TaskResult& run, FaultSetup& faults,
                  const sim::FaultInjectingRobot& monitored,
                  const execution::RobotExecutor& executor, const planning::TaskPlan& plan,
                  double t_exec0) {
  TrialRecord& record = t.record;
  FaultEvidence evidence;
  evidence.t0 = t_exec0;
  evidence.injected = monitored.events();
  evidence.events = record.events;
  for (const std::size_t c : run.disassembly.unremovable) {
    evidence.unremovable.push_back(t.prior.component(c).name);
  }
  for (const planning::PlanStep& s : plan.disassembly.steps) {
    const std::string& name = t.prior.component(s.component).name;
    const bool came_out =
        std::any_of(run.removed.steps.begin(), run.removed.steps.end(),
                    [&](const planning::PlanStep& r) { return r.component == s.component; });
    if (!came_out && std::find(evidence.not_removed.begin(), evidence.not_removed.end(), name) ==
                         evidence.not_removed.end()) {
      evidence.not_removed.push_back(name);
    }
  }
  record.not_removed = evidence.not_removed;
  evidence.perceived = record.perception.components;
  evidence.spikes_rejected = executor.spikes_rejected();
  evidence.first_spike_t = executor.first_spike_t();
  record.ft_spikes_rejected = evidence.spikes_rejected;
  record.safety = safety_record(monitored.safety(), t_exec0);
  evidence.safety = record.safety;
  evidence.success = record.success;
  evidence.reason = record.reason;
  record.faults = std::move(faults.records);
  evaluate_faults(record.faults, evidence);
}

}  // namespace maintbot::experiments::internal
