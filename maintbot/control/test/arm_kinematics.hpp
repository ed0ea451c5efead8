// Test-only kinematics of a 6R arm shaped like the Schunk LWA4p (DESIGN.md, "Facts to build on"),
// so the controller can be exercised on realistic Jacobians before the robot module exists. The
// real kinematics come from the robot module's MJCF; control only ever sees J as a matrix.
//
// Chain (each joint turns about its own z axis):
//   joint 1 at z = 0.11 m above the base, axis z (base roll)
//   joint 2 rotated +90° about x (shoulder pivot)
//   joint 3 0.350 m along joint-2 y (upper arm), rotated −90° about x so it rolls about the arm
//   joint 4 rotated −90° about x (elbow pivot)
//   joint 5 0.305 m along the forearm with a 0.0053 m lateral offset, rotated back +90° about x
//   joint 6 rotated −90° about x (wrist pivot), then the TCP `tool_length` along the wrist axis.
// At q = 0 the arm stands straight up, rolls 1, 3, 5 aligned: a singular configuration.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "maintbot/control/limits.hpp"
#include "maintbot/core/pose.hpp"

namespace maintbot::control::testing {

inline Pose rot_x(double angle) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, Vector3::UnitX()).toRotationMatrix();
  return X;
}

inline Pose translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(x, y, z);
  return X;
}

// Four markers on a 0.14 m square 0.4 m in front of a TCP at X_WT (along its z): what the
// controller tests and benchmarks servo on.
inline std::array<Vector3, 4> marker_square(const Pose& X_WT) {
  std::array<Vector3, 4> points;
  for (int i = 0; i < 4; ++i) {
    points[static_cast<std::size_t>(i)] =
        X_WT * Vector3(i % 2 == 0 ? -0.07 : 0.07, i < 2 ? -0.07 : 0.07, 0.4);
  }
  return points;
}

class ArmKinematics {
 public:
  explicit ArmKinematics(double tool_length = 0.1) {
    constexpr double kHalfPi = std::numbers::pi / 2;
    X_parent_joint_[0] = translation(0, 0, 0.11);
    X_parent_joint_[1] = rot_x(kHalfPi);
    X_parent_joint_[2] = translation(0, 0.350, 0) * rot_x(-kHalfPi);
    X_parent_joint_[3] = rot_x(-kHalfPi);
    X_parent_joint_[4] = translation(0.0053, -0.305, 0) * rot_x(kHalfPi);
    X_parent_joint_[5] = rot_x(-kHalfPi);
    X_6T_ = rot_x(kHalfPi) * translation(0, 0, tool_length);
  }

  // Pose of the TCP T in the base/world frame W; joint frames (after their rotation) on request.
  [[nodiscard]] Pose forward(const JointVector& q, std::array<Pose, 6>* joints = nullptr) const {
    Pose X = Pose::Identity();
    for (int i = 0; i < kNumJoints; ++i) {
      Pose R = Pose::Identity();
      R.linear() = Eigen::AngleAxisd(q(i), Vector3::UnitZ()).toRotationMatrix();
      X = X * X_parent_joint_[static_cast<std::size_t>(i)] * R;
      if (joints != nullptr) (*joints)[static_cast<std::size_t>(i)] = X;
    }
    return X * X_6T_;
  }

  // Geometric Jacobian: V_WT = [velocity of T's origin; angular velocity] in W = J·q̇.
  [[nodiscard]] JointMatrix jacobian(const JointVector& q) const {
    std::array<Pose, 6> joints;
    const Pose X_WT = forward(q, &joints);
    JointMatrix J(6, kNumJoints);
    for (int i = 0; i < kNumJoints; ++i) {
      const Pose& X_WJ = joints[static_cast<std::size_t>(i)];
      const Vector3 axis = X_WJ.linear().col(2);
      J.col(i).head<3>() = axis.cross(X_WT.translation() - X_WJ.translation());
      J.col(i).tail<3>() = axis;
    }
    return J;
  }

 private:
  std::array<Pose, 6> X_parent_joint_;
  Pose X_6T_;
};

// Moves a pose by the twist V (in W, about the frame's origin) held for `dt`.
inline Pose integrate_world_twist(const Pose& X_WT, const Twist& V, double dt) {
  Pose X = X_WT;
  X.translation() += V.head<3>() * dt;
  const Vector3 w = V.tail<3>() * dt;
  if (w.norm() > 0.0) {
    X.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * X.linear();
  }
  return X;
}

}  // namespace maintbot::control::testing
