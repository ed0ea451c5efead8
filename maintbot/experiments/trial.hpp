// One trial of the paper's section VII on the simulated cell: randomize the world within the
// scenario's uncertainty, perceive, plan, decompose at run time and execute the disassembly and
// then the assembly through the interpreter, the switching controller and the simulator, and check
// that every component is back within tolerance.
#pragma once

#include <cstdint>
#include <string>

#include "maintbot/experiments/metrics.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::experiments {

struct TrialOptions {
  std::string profile = "fast";
  std::uint64_t seed = 1;
  int index = 0;
  std::string arm_mjcf;               // the arm's MJCF (robots/lwa4p/lwa4p.xml)
  double ft_noise = 0.3;              // N, σ per axis of the wrist F/T
  double pixel_noise = 0.5;           // px, σ of the point features
  double localization_noise = 0.001;  // m, σ per axis of the perceived work-piece position
  double localization_angle_noise = 0.005;  // rad, σ of the perceived yaw
  double position_tolerance = 0.002;  // m: a component is "back" within this of its place
  double angle_tolerance = 0.05;      // rad (axis direction only for cylinders)
  bool randomize = true;              // off: the world is exactly the CAD prior
};

// Runs one trial; never throws for a task that fails (the record says why), only for bad input.
[[nodiscard]] TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options);

}  // namespace maintbot::experiments
