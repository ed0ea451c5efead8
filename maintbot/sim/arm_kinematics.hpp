// The arm of the cell from its file, so robot::SerialChain and the simulated arm share one source
// of truth: an MJCF arm (robots/lwa4p/lwa4p.xml) as written, or a URDF arm turned into MJCF
// (sim/urdf_arm.hpp). MuJoCo compiles it here and its chain is read back; the robot module stays
// free of MuJoCo (docs/sim.md).
#pragma once

#include <string>
#include <vector>

#include "maintbot/motion/arm_geometry.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::sim {

// MJCF names the sim module relies on in an arm file (see the header of lwa4p.xml): joints
// j1..jN in chain order (N = 6..8) moving bodies link1..linkN, motors a1..aN; numeric
// "maintbot_velocity_limits" (N values, rad/s: MJCF has no field for them) and, optionally,
// "maintbot_home_seed" (N values: where the home configuration's IK starts).
inline constexpr const char* kFlangeBody = "flange";
inline constexpr const char* kFlangeSite = "flange_site";  // the flange face: frame F
inline constexpr const char* kForceTorqueSite = "ft";
inline constexpr const char* kWristCamera = "wrist_camera";
inline constexpr const char* kVelocityLimits = "maintbot_velocity_limits";
inline constexpr const char* kHomeSeed = "maintbot_home_seed";

// The arm file a --robot argument names: a .urdf or .xml file as given; a folder (robots/NAME or
// a path) holding NAME.xml or NAME.urdf; a bare NAME under maintbot's robots/. Throws InputError
// saying what it looked for.
[[nodiscard]] std::string resolve_arm_file(const std::string& robot);

// The arm's MJCF text: the file itself, or the MJCF written from a URDF file.
[[nodiscard]] std::string arm_mjcf_text(const std::string& arm_path);

// Compiles an arm file (MJCF or URDF) alone and reads its chain.
[[nodiscard]] robot::SerialChain load_arm_kinematics(const std::string& arm_path);

// The arm's colliding geoms (contype or conaffinity not 0) on bodies link1..linkN and the
// bodies welded to them, as path-planning shapes on the link of the nearest joint, unpadded:
// capsules, cylinders, boxes and spheres (a capsule of no length); meshes are left out.
[[nodiscard]] std::vector<motion::LinkShape> arm_link_shapes(const std::string& arm_path);

// The LWA4p arm file among maintbot's data (core/data_dir.hpp).
[[nodiscard]] std::string default_arm_mjcf_path();

// The home pose of the flange F: pointing straight down 0.45 m in front of the arm's base and
// 0.355 m above the table, its x towards the base, so the wrist camera beside it looks straight
// down at the work area (the LWA4p's home, docs/sim.md). A viewpoint needs no millimetres: the
// LWA4p's home is 5.3 mm to the side (its forearm offset) and stays as it was.
[[nodiscard]] Pose flange_home_W();
inline constexpr robot::PoseTolerance kHomeTolerance{0.01, 0.01};
[[nodiscard]] robot::IkStep home_ik_step();

// Where the wrist camera looks straight down over the work area (docs/sim.md), found by the one
// IK from the arm's home seed; when the file gives none, from the middle of the joint ranges, or,
// if that solution takes a link (from link 2 on) within 5 cm of the table, from seeds with the
// second and third joints turned, keeping the solution whose links stay highest.
[[nodiscard]] robot::VectorX home_configuration(const std::string& arm_path);

}  // namespace maintbot::sim
