// Kinematics of a serial arm as plain Eigen maths, so controllers never see the simulator.
// The chain is read from the arm's MJCF by the sim module (sim/mjcf_kinematics.hpp) or, for a
// real robot later, from its URDF; here it is only numbers.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::robot {

using VectorX = Eigen::VectorXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Per-joint limits of an arm (SI units).
struct JointLimits {
  VectorX lower;     // rad
  VectorX upper;     // rad
  VectorX velocity;  // rad/s
  VectorX effort;    // N m
  // rad/s², where the arm states it (its drives file; a URDF has none); empty: not stated.
  VectorX acceleration = VectorX();
};

// Frames fixed on the last link L of the arm that everyone needs.
enum class ArmFrame { kFlange, kCamera, kForceTorque };

// Forward kinematics and geometric Jacobians. Jacobians are 6xN, rows [v; w] of the frame's
// origin, both expressed in the world frame W: V_WF = J_WF(q) qd.
class Kinematics {
 public:
  virtual ~Kinematics() = default;

  [[nodiscard]] virtual int dof() const noexcept = 0;
  [[nodiscard]] virtual const JointLimits& limits() const noexcept = 0;
  // Pose X_LF of a named frame on the last link L.
  [[nodiscard]] virtual const Pose& frame_on_last_link(ArmFrame frame) const noexcept = 0;

  // X_WF of a frame F fixed on the last link, given its pose X_LF there.
  [[nodiscard]] virtual Pose forward(const VectorX& q, const Pose& X_LF) const = 0;
  // J_WF of that frame; J must already be 6 x dof() (no allocation here).
  virtual void jacobian(const VectorX& q, const Pose& X_LF, Matrix6X& J) const = 0;

  // Convenience for the named frames.
  [[nodiscard]] Pose forward(const VectorX& q, ArmFrame frame) const {
    return forward(q, frame_on_last_link(frame));
  }
  void jacobian(const VectorX& q, ArmFrame frame, Matrix6X& J) const {
    jacobian(q, frame_on_last_link(frame), J);
  }
};

enum class JointType { kRevolute, kPrismatic };

// One joint of a serial chain: X_PJ is the joint frame J in the previous joint's moving frame P
// (for the first joint, in the base frame B) at q = 0; the joint moves about/along axis_J.
struct ChainJoint {
  std::string name;
  Pose X_PJ = Pose::Identity();
  Vector3 axis_J = Vector3::UnitZ();
  JointType type = JointType::kRevolute;
};

// A serial chain with at most kMaxDof joints; evaluation never allocates.
class SerialChain final : public Kinematics {
 public:
  static constexpr int kMaxDof = 8;

  // Throws InputError when the chain is empty, too long, an axis is not unit or limits do not
  // match the joint count. X_WB places the base in the world. Named frames are X_L*.
  SerialChain(Pose X_WB, std::vector<ChainJoint> joints, JointLimits limits, Pose X_LFlange,
              Pose X_LCamera, Pose X_LForceTorque);

  [[nodiscard]] int dof() const noexcept override { return static_cast<int>(joints_.size()); }
  [[nodiscard]] const JointLimits& limits() const noexcept override { return limits_; }
  [[nodiscard]] const Pose& frame_on_last_link(ArmFrame frame) const noexcept override;
  [[nodiscard]] Pose forward(const VectorX& q, const Pose& X_LF) const override;
  void jacobian(const VectorX& q, const Pose& X_LF, Matrix6X& J) const override;

  using Kinematics::forward;
  using Kinematics::jacobian;

  [[nodiscard]] const std::vector<ChainJoint>& joints() const noexcept { return joints_; }
  [[nodiscard]] const Pose& base() const noexcept { return X_WB_; }

 private:
  // Pose of every joint frame in W after its own motion; returns X_WL of the last link.
  Pose joint_frames(const VectorX& q, std::array<Pose, kMaxDof>& X_WJ) const;

  Pose X_WB_;
  std::vector<ChainJoint> joints_;
  JointLimits limits_;
  std::array<Pose, 3> named_frames_;
};

}  // namespace maintbot::robot
