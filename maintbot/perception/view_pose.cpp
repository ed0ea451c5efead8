#include "maintbot/perception/view_pose.hpp"

#include <cmath>
#include <limits>

#include "maintbot/robot/inverse_kinematics.hpp"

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

std::vector<Pose> views_around(const Vector3& target) {
  std::vector<Pose> views;
  for (const Vector3& offset :
       {Vector3(-0.10, -0.12, 0.30), Vector3(-0.10, 0.12, 0.30), Vector3(-0.16, 0.0, 0.28),
        Vector3(0.04, -0.16, 0.28), Vector3(0.04, 0.16, 0.28), Vector3(-0.04, 0.0, 0.34)}) {
    views.push_back(look_at(target + offset, target));
  }
  return views;
}

std::optional<robot::VectorX> camera_ik(const robot::Kinematics& kinematics, const Pose& X_LC,
                                        const Pose& X_WC, robot::VectorX q,
                                        double position_tolerance, double axis_tolerance,
                                        double max_step_rad) {
  const Vector3 z_goal = X_WC.linear().col(2);
  // The camera's position and optical axis; the roll about the axis is free.
  const auto error = [&](const Pose& X) {
    Vector6 e;
    e.head<3>() = X_WC.translation() - X.translation();
    e.tail<3>() = X.linear().col(2).cross(z_goal);
    return e;
  };
  robot::IkStep step;
  step.max_iterations = 500;
  step.max_step_rad = max_step_rad;
  robot::IkResult ik = robot::solve_ik(
      kinematics, X_LC, std::move(q), error, [](const Vector6& e) { return e.norm() < 1e-9; },
      step);
  if (ik.converged) return std::move(ik.q);
  q = std::move(ik.q);
  const Pose X = kinematics.forward(q, X_LC);
  if ((X.translation() - X_WC.translation()).norm() < position_tolerance &&
      X.linear().col(2).dot(z_goal) > std::cos(axis_tolerance)) {
    return q;
  }
  return std::nullopt;
}

}  // namespace maintbot::perception
