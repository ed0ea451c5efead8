// The arm MJCF of a robot read from URDF (robot::RobotDescription), written to the conventions
// sim relies on (the header of robots/lwa4p/lwa4p.xml): the body moved by joint k is "link<k>",
// its hinge or slide "j<k>" with the URDF range, its torque motor "a<k>" with the effort limit as
// ctrlrange; fixed links are bodies of their own ("arm_<urdf name>"); the tip link carries a
// 20 mm tool-changer plate, body "flange" with site "ft" at the tip and "flange_site" on its face
// (turned about the tip's z in quarter turns to keep the home configuration off the limits);
// the last link carries the eye-in-hand camera "wrist_camera" beside the flange, looking along
// it. Velocity limits go to <custom> numeric "maintbot_velocity_limits". Collision geometry comes
// from the URDF's <collision> boxes, cylinders, spheres and STL meshes (MuJoCo 2.2.2 reads STL,
// colliding as its convex hull); the root link and link 1 collide with nothing, as in lwa4p.xml.
#pragma once

#include <string>

#include "maintbot/robot/robot_description.hpp"

namespace maintbot::sim {

// Reflected rotor inertia a drive gets when its file gives none: proportional to the effort
// limit, 0.3 kg m^2 at the LWA4p's 370 N m shoulder (its MJCF's value).
inline constexpr double kArmaturePerNewtonMetre = 0.3 / 370.0;

[[nodiscard]] std::string arm_mjcf_from_description(const robot::RobotDescription& robot);

}  // namespace maintbot::sim
