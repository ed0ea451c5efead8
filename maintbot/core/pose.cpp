#include "maintbot/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace maintbot {

Pose pose_from_xyz_rpy(const Vector3& p, const Vector3& rpy) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vector3::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

Vector3 rpy_from_rotation(const Rotation& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Vector3 rotation_vector(const Rotation& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Vector6 pose_error(const Pose& X_WA, const Pose& X_WG) {
  Vector6 e;
  e.head<3>() = X_WG.translation() - X_WA.translation();
  e.tail<3>() = rotation_vector(X_WG.linear() * X_WA.linear().transpose());
  return e;
}

double translation_distance(const Pose& X_WA, const Pose& X_WB) {
  return (X_WA.translation() - X_WB.translation()).norm();
}

double rotation_angle(const Pose& X_WA, const Pose& X_WB) {
  return Eigen::AngleAxisd(X_WA.linear().transpose() * X_WB.linear()).angle();
}

Pose translated(const Pose& X, const Vector3& d_W) {
  Pose Y = X;
  Y.translation() += d_W;
  return Y;
}

Pose rotated_about_own_z(const Pose& X, double angle) {
  Pose Y = X;
  Y.linear() = X.linear() * Eigen::AngleAxisd(angle, Vector3::UnitZ()).toRotationMatrix();
  return Y;
}

Rotation skew(const Vector3& v) {
  Rotation S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Matrix6 twist_adjoint(const Pose& X_AB) {
  const Rotation& R = X_AB.linear();
  Matrix6 Ad = Matrix6::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = skew(X_AB.translation()) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

Vector3 any_orthogonal(const Vector3& v) {
  const Vector3 n = v.normalized();
  const Vector3 helper = std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  return n.cross(helper).normalized();
}

}  // namespace maintbot
