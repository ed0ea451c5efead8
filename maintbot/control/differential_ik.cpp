#include "maintbot/control/differential_ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace maintbot::control {

namespace {
constexpr std::string_view kComponent = "control.differential_ik";
}  // namespace

void DifferentialIk::configure(const DifferentialIkParams& params, const JointLimits& limits,
                               double period) {
  validate_joint_limits(limits, kComponent);
  internal::require_positive(period, kComponent, "period");
  internal::require_positive(params.singular_value_threshold, kComponent,
                             "singular_value_threshold");
  internal::require_non_negative(params.max_damping, kComponent, "max_damping");
  internal::require_non_negative(params.joint_limit_margin, kComponent, "joint_limit_margin");
  internal::require_non_negative(params.null_space.posture, kComponent, "null_space.posture");
  internal::require_non_negative(params.null_space.limits, kComponent, "null_space.limits");
  const double smallest_range = (limits.position_max - limits.position_min).minCoeff();
  if (2.0 * params.joint_limit_margin >= smallest_range) {
    internal::throw_config_error(kComponent, "joint_limit_margin leaves no joint range");
  }
  params_ = params;
  limits_ = limits;
  period_ = period;
  configured_ = true;
}

void DifferentialIk::solve_by_svd(const JointMatrix& J_free, const Twist& V, double lambda2,
                                  JointVector& x) noexcept {
  svd_.compute(J_free, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sigma = svd_.singularValues();
  JointVector projected = JointVector::Zero(svd_.cols());
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const double s = sigma(i);
    const double denominator = s * s + lambda2;
    if (denominator > 0.0 && s > 0.0) projected(i) = s / denominator * svd_.matrixU().col(i).dot(V);
  }
  x = svd_.matrixV() * projected;
}

void DifferentialIk::solve(const JointMatrix& J_free, int free_joints, const Twist& V,
                           double lambda2, JointVector& x) noexcept {
  // Jᵀ(J Jᵀ + λ²)⁻¹ = (Jᵀ J + λ²)⁻¹ Jᵀ = V Σᵀ(Σ Σᵀ + λ²)⁻¹ Uᵀ: the SVD formula, σ = 0 giving 0.
  if (free_joints >= 6) {
    Matrix6 A = J_free * J_free.transpose();
    A.diagonal().array() += lambda2;
    row_llt_.compute(A);
    if (row_llt_.info() == Eigen::Success) {
      x.noalias() = J_free.transpose() * row_llt_.solve(V);
      return;
    }
  } else {
    // A held joint's zero column gives a zero row and column; 1 on its diagonal keeps A definite
    // and its x at 0 (its right-hand side is 0).
    const Eigen::Index n = J_free.cols();
    JointGram A = J_free.transpose() * J_free;
    for (Eigen::Index i = 0; i < n; ++i) {
      A(i, i) += J_free.col(i).squaredNorm() > 0.0 ? lambda2 : 1.0;
    }
    column_llt_.compute(A);
    if (column_llt_.info() == Eigen::Success) {
      x.noalias() = column_llt_.solve(J_free.transpose() * V);
      return;
    }
  }
  solve_by_svd(J_free, V, lambda2, x);
}

double DifferentialIk::smallest_singular_value(const JointMatrix& J) noexcept {
  // The singular values of J are the square roots of the eigenvalues of the smaller Gram matrix.
  if (J.cols() >= 6) {
    row_eigen_.compute(J * J.transpose(), Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(row_eigen_.eigenvalues()(0), 0.0));
  }
  column_eigen_.compute(J.transpose() * J, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(column_eigen_.eigenvalues()(0), 0.0));
}

ControlStatus DifferentialIk::update(const JointMatrix& J, const JointVector& q, const Twist& V_WT,
                                     JointVector& qd) noexcept {
  const Eigen::Index n = q.size();
  qd.setZero(n);
  saturated_ = 0;
  if (!configured_) return ControlStatus::kNotConfigured;
  if (J.cols() != n || n != limits_.dof() || !internal::all_finite(J) || !internal::all_finite(q) ||
      !internal::all_finite(V_WT)) {
    return ControlStatus::kStoppedNonFinite;
  }
  JointVector lo;
  JointVector hi;
  internal::joint_velocity_box(limits_, q, params_.joint_limit_margin, period_, lo, hi);

  // Adaptive damping from the conditioning of the full Jacobian.
  min_singular_value_ = smallest_singular_value(J);
  const double eps = params_.singular_value_threshold;
  const double ratio = min_singular_value_ / eps;
  const double lambda2 =
      ratio < 1.0 ? params_.max_damping * params_.max_damping * (1.0 - ratio * ratio) : 0.0;
  damping_ = std::sqrt(lambda2);

  // A redundant arm's secondary motion, inside the braking box (one component per joint).
  secondary_.setZero(n);
  if (n > 6) {
    const JointVector middle;  // empty: the middle of the ranges
    posture_motion(limits_.position_min, limits_.position_max, middle, q, params_.null_space,
                   secondary_);
    secondary_ = secondary_.cwiseMax(lo).cwiseMin(hi);
  }

  std::array<bool, kMaxJoints> free{};
  free.fill(true);
  JointMatrix J_free = J;
  JointVector fixed = JointVector::Zero(n);  // velocities of the saturated joints
  JointVector offset = secondary_;           // qd_0 of the free joints
  JointVector x;
  for (Eigen::Index iteration = 0; iteration < n; ++iteration) {
    const Twist residual = V_WT - J * fixed - J_free * offset;
    solve(J_free, static_cast<int>(n - iteration), residual, lambda2, x);
    x += offset;
    // The free joint furthest outside its box, measured as how far it must be scaled back.
    int worst = -1;
    double worst_excess = 1.0;
    for (int i = 0; i < n; ++i) {
      if (!free[static_cast<std::size_t>(i)]) continue;
      double excess = 0.0;
      if (x(i) > hi(i)) excess = hi(i) > 0.0 ? x(i) / hi(i) : HUGE_VAL;
      if (x(i) < lo(i)) excess = lo(i) < 0.0 ? x(i) / lo(i) : HUGE_VAL;
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = i;
      }
    }
    if (worst < 0) break;
    fixed(worst) = std::clamp(x(worst), lo(worst), hi(worst));
    free[static_cast<std::size_t>(worst)] = false;
    J_free.col(worst).setZero();
    offset(worst) = 0.0;
    x(worst) = 0.0;
    ++saturated_;
  }
  // A joint freed of its excess above may be pushed out by the last re-solve only through
  // round-off; the clamp makes the box exact.
  for (int i = 0; i < n; ++i) {
    const double v = free[static_cast<std::size_t>(i)] ? x(i) : fixed(i);
    qd(i) = std::clamp(v, lo(i), hi(i));
  }
  if (!internal::all_finite(qd)) {
    qd.setZero();
    return ControlStatus::kStoppedNonFinite;
  }
  return saturated_ > 0 ? ControlStatus::kLimited : ControlStatus::kOk;
}

}  // namespace maintbot::control
