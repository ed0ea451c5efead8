// Collision shapes of the arm for path planning, fixed on its links. Link k is the body moved by
// joint k (its frame is joint k's frame after the joint's motion, as in robot::SerialChain and in
// the MJCF bodies link1..link6); shapes held by the arm (tool, part) sit on the last link.
#pragma once

#include <span>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::motion {

enum class ShapeKind { kCapsule, kCylinder, kBox };

// A capsule or cylinder has its axis along the shape frame's z; a box its full size.
struct LinkShape {
  int link = 0;  // 1..dof
  ShapeKind kind = ShapeKind::kCapsule;
  Pose X_LS = Pose::Identity();
  double radius = 0.0;
  double length = 0.0;  // capsule: of the segment between the cap centres; cylinder: full
  Vector3 box_size = Vector3::Zero();
};

// The LWA4p's link geometry from robots/lwa4p/lwa4p.xml (links 2..6, the camera housing and the
// flange; the base and link 1 are left out as in the MJCF, where they collide with nothing and
// only turn in place about the vertical axis), each grown by `padding` (m).
[[nodiscard]] std::vector<LinkShape> lwa4p_link_shapes(double padding);

// `shapes` each grown by `padding` (m): radii by it, boxes by it on every side.
[[nodiscard]] std::vector<LinkShape> padded(std::vector<LinkShape> shapes, double padding);

// A box held on the last link, from z_low to z_high along the flange axis (a tool body, or a
// part in the gripper), given in the flange frame F.
[[nodiscard]] LinkShape held_box(const robot::Kinematics& kinematics, const Vector3& size,
                                 double z_low_F, double padding, int dof);

// X_WL of every link 1..dof at q (index 0 is link 1).
void link_poses(const robot::SerialChain& chain, const robot::VectorX& q, std::vector<Pose>& X_WL);

// The height (world z) of the lowest point of `shape` placed at X_WS (its axis along its z).
[[nodiscard]] double lowest_point_z(const LinkShape& shape, const Pose& X_WS);

// The height above the arm's base of the lowest point of its link shapes from link 2 on (link 1
// only turns in place on its base) at q.
[[nodiscard]] double lowest_link_clearance(const robot::SerialChain& chain,
                                           std::span<const LinkShape> shapes,
                                           const robot::VectorX& q);

}  // namespace maintbot::motion
