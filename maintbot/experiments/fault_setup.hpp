// Inside the experiments module only (it names sim types): how a trial injects its faults and
// judges how each one ended.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "maintbot/experiments/faults.hpp"
#include "maintbot/experiments/metrics.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/sim/fault_injection.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::experiments::internal {

struct FaultSetup {
  sim::SimFaults sim;  // the trial's own sensor noise with the faults' additions
  sim::TimedFaults timed;
  bool localization_error = false;
  Pose X_error = Pose::Identity();   // applied to every perceived pose: X_WC ← X_error · X_WC
  std::vector<FaultRecord> records;  // one per fault: target and what is injected
};

// Decides, from the plan and the seed, where and when each fault strikes. `t0`: the robot time
// at which execution starts. The missing part is the trial's variant (set before the cell is
// built); here it is only recorded.
[[nodiscard]] FaultSetup setup_faults(const model::Assembly& prior, const planning::Plan& plan,
                                      const std::vector<FaultSpec>& faults,
                                      const sim::SimFaults& base, double t0, std::uint64_t seed,
                                      const std::string& variant_description);

struct FaultEvidence {
  double t0 = 0.0;  // robot time at the start of execution
  std::vector<sim::InjectionEvent> injected;
  std::vector<FailureEvent> events;      // the interpreter's, t since execution start
  std::vector<std::string> unremovable;  // given up on in the disassembly
  std::vector<std::string> not_removed;  // non-base components still in place after it
  std::vector<ComponentPerception> perceived;
  std::int64_t spikes_rejected = 0;
  double first_spike_t = -1.0;  // robot time
  SafetyRecord safety;
  bool success = false;
  std::string reason;
};

void evaluate_faults(std::vector<FaultRecord>& records, const FaultEvidence& evidence);

}  // namespace maintbot::experiments::internal
