#include "maintbot/robot/inverse_kinematics.hpp"

#include <Eigen/SVD>
#include <algorithm>

#include "maintbot/core/redundancy.hpp"

namespace maintbot::robot {
namespace {

// dq_0 of IkStep's null-space motion at q (core/redundancy.hpp).
VectorX secondary_motion(const JointLimits& limits, const IkStep& step, const VectorX& q) {
  VectorX dq0(q.size());
  const Eigen::Map<const VectorX> preferred(step.preferred_q.data(),
                                            static_cast<Eigen::Index>(step.preferred_q.size()));
  posture_motion(limits.lower, limits.upper, preferred, q, {step.posture_gain, step.limit_gain},
                 dq0);
  return dq0;
}

// The step of a redundant chain: dq_0 projected onto the exact null space of J (from its SVD: a
// damped projector would leak a little of dq_0 into the task and hold the error above its
// tolerance).
VectorX redundant_step(const Matrix6X& J, const JointLimits& limits, const IkStep& step,
                       const VectorX& q, const VectorX& dq_task) {
  constexpr double kSingular = 1e-6;  // relative singular value below which a direction is free
  const VectorX dq0 = secondary_motion(limits, step, q);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const VectorX& sigma = svd.singularValues();
  const double floor = kSingular * std::max(sigma.size() > 0 ? sigma[0] : 0.0, 1e-12);
  Eigen::Index rank = 0;
  while (rank < sigma.size() && sigma[rank] > floor) ++rank;
  const auto null = svd.matrixV().rightCols(q.size() - rank);
  return dq_task + null * (null.transpose() * dq0);
}

}  // namespace

IkResult solve_ik(const Kinematics& kinematics, const Pose& X_LF, VectorX q,
                  const IkErrorTerm& error, const IkDone& done, const IkStep& step) {
  const JointLimits& limits = kinematics.limits();
  Matrix6X J(6, kinematics.dof());
  const bool redundant = kinematics.dof() > 6;
  IkResult result;
  VectorX q_done;  // a redundant chain's last iterate that held `done`
  int settling = 0;
  for (; result.iterations < step.max_iterations; ++result.iterations) {
    const Vector6 e = error(kinematics.forward(q, X_LF));
    const bool holds = done(e);
    if (holds) result.converged = true;
    if (holds && (!redundant || settling++ >= step.settling_iterations)) break;
    if (result.converged && !holds) {  // the self-motion left the tolerance: the last one held
      q = q_done;
      break;
    }
    if (holds) q_done = q;
    kinematics.jacobian(q, X_LF, J);
    const Matrix6 JJt = J * J.transpose() + step.damping_squared * Matrix6::Identity();
    VectorX dq = J.transpose() * JJt.ldlt().solve(e);
    if (redundant) dq = redundant_step(J, limits, step, q, dq);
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
