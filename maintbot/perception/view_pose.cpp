#include "maintbot/perception/view_pose.hpp"

#include <cmath>
#include <limits>

namespace maintbot::perception {

Pose look_at(const Vector3& eye, const Vector3& target) {
  const Vector3 z = (target - eye).normalized();
  Vector3 x = Vector3::UnitZ().cross(z);
  if (x.norm() < 1e-6) x = Vector3::UnitY();
  x.normalize();
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

std::optional<robot::VectorX> camera_ik(const robot::Kinematics& kinematics, const Pose& X_LC,
                                        const Pose& X_WC, robot::VectorX q,
                                        double position_tolerance, double axis_tolerance,
                                        double max_step_rad) {
  const Vector3 z_goal = X_WC.linear().col(2);
  robot::Matrix6X J(6, kinematics.dof());
  for (int it = 0; it < 500; ++it) {
    const Pose X = kinematics.forward(q, X_LC);
    Vector6 e;
    e.head<3>() = X_WC.translation() - X.translation();
    e.tail<3>() = X.linear().col(2).cross(z_goal);
    if (e.norm() < 1e-9) return q;
    kinematics.jacobian(q, X_LC, J);
    const Matrix6 JJt = J * J.transpose() + 1e-4 * Matrix6::Identity();
    robot::VectorX dq = J.transpose() * JJt.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > max_step_rad) dq *= max_step_rad / step;
    q = (q + dq).cwiseMax(kinematics.limits().lower).cwiseMin(kinematics.limits().upper);
  }
  const Pose X = kinematics.forward(q, X_LC);
  if ((X.translation() - X_WC.translation()).norm() < position_tolerance &&
      X.linear().col(2).dot(z_goal) > std::cos(axis_tolerance)) {
    return q;
  }
  return std::nullopt;
}

}  // namespace maintbot::perception
