#include "maintbot/robot/inverse_kinematics.hpp"

namespace maintbot::robot {

IkResult solve_ik(const Kinematics& kinematics, const Pose& X_LF, VectorX q,
                  const IkErrorTerm& error, const IkDone& done, const IkStep& step) {
  const JointLimits& limits = kinematics.limits();
  Matrix6X J(6, kinematics.dof());
  IkResult result;
  for (; result.iterations < step.max_iterations; ++result.iterations) {
    const Vector6 e = error(kinematics.forward(q, X_LF));
    if (done(e)) {
      result.converged = true;
      break;
    }
    kinematics.jacobian(q, X_LF, J);
    const Matrix6 JJt = J * J.transpose() + step.damping_squared * Matrix6::Identity();
    VectorX dq = J.transpose() * JJt.ldlt().solve(e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > step.max_step_rad) dq *= step.max_step_rad / largest;
    q = step.clamp_to_limits ? VectorX((q + dq).cwiseMax(limits.lower).cwiseMin(limits.upper))
                             : VectorX(q + dq);
  }
  result.q = std::move(q);
  return result;
}

IkResult solve_pose_ik(const Kinematics& kinematics, const Pose& X_LF, const Pose& X_WG, VectorX q,
                       const PoseTolerance& tolerance, const IkStep& step) {
  return solve_ik(
      kinematics, X_LF, std::move(q), [&X_WG](const Pose& X_WF) { return pose_error(X_WF, X_WG); },
      [&tolerance](const Vector6& e) {
        return e.head<3>().norm() < tolerance.position_m &&
               e.tail<3>().norm() < tolerance.angle_rad;
      },
      step);
}

}  // namespace maintbot::robot
