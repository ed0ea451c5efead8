// Poses, twists and wrenches on Eigen, named after Drake's monogram notation:
// X_WT is the pose of frame T measured in frame W, p_WC a position, R_WT a rotation,
// V_WT a spatial velocity (twist) and F a spatial force (wrench).
#pragma once

#include <Eigen/Geometry>

namespace maintbot {

using Vector3 = Eigen::Vector3d;
using Rotation = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

// Spatial vectors are [linear; angular] in maintbot: v = [vx vy vz wx wy wz],
// F = [fx fy fz tx ty tz]. This matches the paper's control vector d = (p_x p_y p_z α β γ).
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Twist = Vector6;
using Wrench = Vector6;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Pose from a translation and roll-pitch-yaw angles (radians, extrinsic x then y then z,
// R = Rz(yaw) Ry(pitch) Rx(roll)).
[[nodiscard]] Pose pose_from_xyz_rpy(const Vector3& p, const Vector3& rpy);
// Roll-pitch-yaw of a rotation matrix, inverse of the above (pitch in [-pi/2, pi/2]).
[[nodiscard]] Vector3 rpy_from_rotation(const Rotation& R);

// Rotation vector (axis * angle, angle in [0, pi]) of R; the log map of SO(3).
[[nodiscard]] Vector3 rotation_vector(const Rotation& R);

// Pose error of X_WA relative to the goal X_WG as a 6-vector [p_G - p_A; rotvec(R_G R_A^T)],
// both parts expressed in W. Driving a frame with twist k * error makes it converge to G.
[[nodiscard]] Vector6 pose_error(const Pose& X_WA, const Pose& X_WG);

// Translational distance and rotation angle between two poses.
[[nodiscard]] double translation_distance(const Pose& X_WA, const Pose& X_WB);
[[nodiscard]] double rotation_angle(const Pose& X_WA, const Pose& X_WB);

// X moved by d_W (world frame), orientation unchanged.
[[nodiscard]] Pose translated(const Pose& X, const Vector3& d_W);
// X turned by `angle` about its own z-axis (a tool turning about its axis).
[[nodiscard]] Pose rotated_about_own_z(const Pose& X, double angle);

// Skew-symmetric matrix [v]x with [v]x w = v x w.
[[nodiscard]] Rotation skew(const Vector3& v);

// Adjoint that maps a twist [v; w] expressed in frame B (about B's origin) into frame A
// (about A's origin) given X_AB.
[[nodiscard]] Matrix6 twist_adjoint(const Pose& X_AB);

// Unit vector orthogonal to `v` (which must be non-zero), chosen deterministically.
[[nodiscard]] Vector3 any_orthogonal(const Vector3& v);

}  // namespace maintbot
