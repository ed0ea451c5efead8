// Test and benchmark support: a joint configuration that puts frame F (on the last link) at a
// point p with the orientation it has at the LWA4p's home posture, the arm's yaw turned towards
// p, found by the one IK from the home posture turned that way. Converges to 1e-10 or stops after
// 500 iterations; the caller checks what it needs.
#pragma once

#include <cmath>

#include "maintbot/robot/inverse_kinematics.hpp"

namespace maintbot::robot::test {

inline const VectorX kLwa4pHome = (VectorX(6) << 0.0, -0.437, -0.993, 0.0, -1.712, 0.0).finished();

struct FacingIk {
  VectorX q;
  Pose X_WG;  // the pose asked for
};

inline FacingIk facing_ik(const Kinematics& kin, const Pose& X_LF, const Vector3& p) {
  VectorX q = kLwa4pHome;
  const double yaw = std::atan2(p.y(), p.x());
  Pose X_WG = kin.forward(q, X_LF);
  X_WG.linear() = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix() * X_WG.linear();
  X_WG.translation() = p;
  q[0] = yaw;
  q = solve_ik(
          kin, X_LF, q, [&](const Pose& X) { return pose_error(X, X_WG); },
          [](const Vector6& e) { return e.norm() < 1e-10; }, {.max_iterations = 500})
          .q;
  return {q, X_WG};
}

}  // namespace maintbot::robot::test
