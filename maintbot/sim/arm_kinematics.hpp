// Reads the arm's kinematic chain out of its compiled MJCF, so robot::SerialChain and the
// simulated arm share one source of truth (robots/lwa4p/lwa4p.xml). Choice documented in
// docs/sim.md: MuJoCo parses the MJCF here, the robot module stays free of MuJoCo.
#pragma once

#include <array>
#include <string>

#include "maintbot/robot/kinematics.hpp"

namespace maintbot::sim {

// MJCF names the sim module relies on in an arm file (see the header of lwa4p.xml).
inline constexpr std::array<const char*, 6> kArmJoints{"j1", "j2", "j3", "j4", "j5", "j6"};
inline constexpr std::array<const char*, 6> kArmActuators{"a1", "a2", "a3", "a4", "a5", "a6"};
inline constexpr const char* kFlangeBody = "flange";
inline constexpr const char* kFlangeSite = "flange_site";  // the flange face: frame F
inline constexpr const char* kForceTorqueSite = "ft";
inline constexpr const char* kWristCamera = "wrist_camera";

// Compiles an arm MJCF file and reads its chain (2.0 rad/s velocity limit of the LWA4p).
[[nodiscard]] robot::SerialChain load_arm_kinematics(const std::string& mjcf_path);

// The LWA4p arm file among maintbot's data (core/data_dir.hpp).
[[nodiscard]] std::string default_arm_mjcf_path();

inline constexpr double kLwa4pVelocityLimit = 2.0;  // rad/s, all joints (DESIGN.md)

}  // namespace maintbot::sim
