// The secondary task of a redundant arm (issue 20): one definition of the joint motion that a
// chain of more than six joints makes in the null space of its Jacobian, for the one IK
// (robot/inverse_kinematics) and the control cycle's differential IK (control/differential_ik).
//
//   dq_0 = k_p W (q_p - q) - k_l clamp(grad H(q), -1, 1)
//
// draws q towards the preferred posture q_p (the middle of the joint ranges unless given;
// W = diag(1 / half range^2), normalised to 1 for the narrowest joint) and away from the limits
// with the Chan-Dubey criterion H = sum range^2 / (4 (upper - q)(q - lower)). The units of dq_0
// are those of the gains: a step in rad for the IK's iterations, rad/s for a velocity command.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace maintbot {

struct PostureGains {
  double posture = 0.05;  // k_p
  double limits = 0.3;    // k_l
};

// dq_0 at q for the limits [lower, upper]; `preferred` is q_p, or empty for the middle of the
// ranges. All vectors have q's size except an empty `preferred`.
template <typename Limits, typename Preferred, typename Joints, typename Out>
void posture_motion(const Eigen::MatrixBase<Limits>& lower, const Eigen::MatrixBase<Limits>& upper,
                    const Eigen::MatrixBase<Preferred>& preferred,
                    const Eigen::MatrixBase<Joints>& q, const PostureGains& gains,
                    Eigen::MatrixBase<Out>& dq0) {
  const Eigen::Index n = q.size();
  double largest_weight = 0.0;  // of the narrowest joint: 1 / its half range^2
  for (Eigen::Index i = 0; i < n; ++i) {
    const double half = 0.5 * (upper[i] - lower[i]);
    largest_weight = std::max(largest_weight, 1.0 / (half * half));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double range = upper[i] - lower[i];
    const double q_p = preferred.size() == n ? preferred[i] : 0.5 * (upper[i] + lower[i]);
    const double weight = 4.0 / (range * range) / largest_weight;
    const double to_upper = std::max(upper[i] - q[i], 1e-9);
    const double to_lower = std::max(q[i] - lower[i], 1e-9);
    const double grad = range * range * (2.0 * q[i] - upper[i] - lower[i]) /
                        (4.0 * to_upper * to_upper * to_lower * to_lower);
    dq0[i] = gains.posture * weight * (q_p - q[i]) - gains.limits * std::clamp(grad, -1.0, 1.0);
  }
}

}  // namespace maintbot
