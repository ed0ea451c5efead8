#include "maintbot/robot/kinematics.hpp"

#include <cmath>
#include <utility>

#include "maintbot/core/error.hpp"

namespace maintbot::robot {
namespace {

Pose joint_motion(const ChainJoint& joint, double q) {
  Pose X = Pose::Identity();
  if (joint.type == JointType::kRevolute) {
    X.linear() = Eigen::AngleAxisd(q, joint.axis_J).toRotationMatrix();
  } else {
    X.translation() = q * joint.axis_J;
  }
  return X;
}

}  // namespace

SerialChain::SerialChain(Pose X_WB, std::vector<ChainJoint> joints, JointLimits limits,
                         Pose X_LFlange, Pose X_LCamera, Pose X_LForceTorque)
    : X_WB_(std::move(X_WB)),
      joints_(std::move(joints)),
      limits_(std::move(limits)),
      named_frames_{X_LFlange, X_LCamera, X_LForceTorque} {
  const auto n = static_cast<Eigen::Index>(joints_.size());
  if (joints_.empty() || n > kMaxDof) {
    throw InputError({}, "a serial chain needs 1.." + std::to_string(kMaxDof) + " joints, got " +
                             std::to_string(n));
  }
  for (const ChainJoint& joint : joints_) {
    if (std::abs(joint.axis_J.norm() - 1.0) > 1e-9) {
      throw InputError({}, "joint axis is not a unit vector", joint.name);
    }
  }
  if (limits_.lower.size() != n || limits_.upper.size() != n || limits_.velocity.size() != n ||
      limits_.effort.size() != n ||
      (limits_.acceleration.size() != 0 && limits_.acceleration.size() != n)) {
    throw InputError({}, "joint limits do not match the number of joints");
  }
  if (limits_.acceleration.size() != 0 && !(limits_.acceleration.array() > 0.0).all()) {
    throw InputError({}, "joint acceleration limits must be positive");
  }
}

const Pose& SerialChain::frame_on_last_link(ArmFrame frame) const noexcept {
  return named_frames_[static_cast<std::size_t>(frame)];
}

Pose SerialChain::joint_frames(const VectorX& q, std::array<Pose, kMaxDof>& X_WJ) const {
  Pose X_WP = X_WB_;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Pose X_WJ0 = X_WP * joints_[i].X_PJ;  // joint frame before its motion
    X_WJ[i] = X_WJ0;
    X_WP = X_WJ0 * joint_motion(joints_[i], q[static_cast<Eigen::Index>(i)]);
  }
  return X_WP;
}

Pose SerialChain::forward(const VectorX& q, const Pose& X_LF) const {
  std::array<Pose, kMaxDof> X_WJ;
  return joint_frames(q, X_WJ) * X_LF;
}

void SerialChain::jacobian(const VectorX& q, const Pose& X_LF, Matrix6X& J) const {
  std::array<Pose, kMaxDof> X_WJ;
  const Vector3 p_WF = (joint_frames(q, X_WJ) * X_LF).translation();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Vector3 a_W = X_WJ[i].linear() * joints_[i].axis_J;
    const auto col = static_cast<Eigen::Index>(i);
    if (joints_[i].type == JointType::kRevolute) {
      J.block<3, 1>(0, col) = a_W.cross(p_WF - X_WJ[i].translation());
      J.block<3, 1>(3, col) = a_W;
    } else {
      J.block<3, 1>(0, col) = a_W;
      J.block<3, 1>(3, col).setZero();
    }
  }
}

}  // namespace maintbot::robot
