// One trial of the paper's section VII on the simulated cell: randomize the world within the
// scenario's uncertainty, perceive, plan, decompose at run time and execute the disassembly and
// then the assembly through the interpreter, the switching controller and the simulator, and check
// that every component is back within tolerance.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "maintbot/experiments/metrics.hpp"
#include "maintbot/experiments/transfer_planner.hpp"
#include "maintbot/model/assembly.hpp"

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
  std::string arm_mjcf;               // the arm's MJCF (robots/lwa4p/lwa4p.xml)
  double ft_noise = 0.3;              // N, σ per axis of the wrist F/T
  double pixel_noise = 0.5;           // px, σ of the point features
  PerceptionMode perception = PerceptionMode::kRendered;
  double depth_noise = 0.001;         // m, σ of the rendered depth (kRendered)
  double localization_noise = 0.001;  // m, σ per axis of the perceived work-piece position
  double localization_angle_noise = 0.005;  // rad, σ of the perceived yaw (both kNoiseModel)
  // Transfers between places: planned on the voxel map (kRendered; known boxes only with the
  // noise model) or straight joint-space lines.
  TransferMethod transfers = TransferMethod::kSampling;
  std::string variant;  // experiments::make_variant name; empty: the world is the prior's
  // Boxes standing in the world that no model knows (the perceived map is all that sees them).
  std::vector<KnownBox> obstacles;
  bool execute = true;  // false: stop after perception and planning (the record says what)
  double position_tolerance = 0.002;  // m: a component is "back" within this of its place
  double angle_tolerance = 0.05;      // rad (axis direction only for cylinders)
  bool randomize = true;              // off: the world is exactly the CAD prior
};

// Runs one trial; never throws for a task that fails (the record says why), only for bad input.
[[nodiscard]] TrialRecord run_trial(const model::Assembly& prior, const TrialOptions& options);

}  // namespace maintbot::experiments
