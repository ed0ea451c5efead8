// The joint drives of an arm in the cell (issue 20): the PI-PI cascade's gains and its set-point
// ramp belong to the arm, not to maintbot. They come from a small side file beside the arm file,
// NAME.drives.yaml for NAME.xml or NAME.urdf (docs/sim.md):
//
//   velocity_bandwidth: 80     # rad/s of each joint's velocity loop; the gains follow from each
//                              # joint's inertia (cascade_gains_for_inertia)
//   max_acceleration: 10       # rad/s^2, the ramp of commanded joint velocities
//   gains:                     # optional: every joint's gains as the drive has them, N values each
//     kp_position: [...]       # 1/s
//     ki_position: [...]       # 1/s^2
//     kp_velocity: [...]       # N m s/rad
//     ki_velocity: [...]       # N m/rad
//
// Every key is optional; without a file the cell's defaults (SimConfig) stand.
#pragma once

#include <optional>
#include <string>

#include "maintbot/sim/joint_cascade.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::sim {

struct ArmDrives {
  std::string file;  // the side file read; empty: none beside the arm
  std::optional<double> velocity_bandwidth;
  std::optional<double> max_acceleration;
  std::optional<CascadeGains> gains;
};

// The side file of `arm_path`, or no file. `dof` is the arm's number of joints. Throws InputError
// at file:line:col for a file that is not YAML, an unknown key, a value that is not a positive
// number, or a gain list without one value per joint.
[[nodiscard]] ArmDrives read_arm_drives(const std::string& arm_path, int dof);

// `config` with the drives the file gives.
void apply_arm_drives(const ArmDrives& drives, SimConfig& config);

}  // namespace maintbot::sim
