#include "maintbot/control/ibvs_controller.hpp"

#include <algorithm>
#include <cmath>

#include "maintbot/control/limits.hpp"

namespace maintbot::control {

namespace {
constexpr std::string_view kComponent = "control.ibvs";
}  // namespace

Eigen::Matrix<double, 2, 6> point_interaction_matrix(const Eigen::Vector2d& s,
                                                     double depth) noexcept {
  const double x = s.x();
  const double y = s.y();
  const double inv_z = 1.0 / depth;
  Eigen::Matrix<double, 2, 6> L;
  L << -inv_z, 0.0, x * inv_z, x * y, -(1.0 + x * x), y,  //
      0.0, -inv_z, y * inv_z, 1.0 + y * y, -x * y, -x;
  return L;
}

void IbvsController::configure(const IbvsParams& params) {
  internal::require_positive(params.gain, kComponent, "gain");
  internal::require_non_negative(params.gain_near, kComponent, "gain_near");
  internal::require_positive(params.schedule_error, kComponent, "schedule_error");
  internal::require_non_negative(params.damping, kComponent, "damping");
  internal::require_non_negative(params.singular_value_cutoff, kComponent, "singular_value_cutoff");
  if (params.min_points < 3 || params.min_points > kMaxFeaturePoints) {
    internal::throw_config_error(kComponent, "min_points must be within [3, 8]");
  }
  params_ = params;
  L_.resize(2 * kMaxFeaturePoints, 6);
  error_.resize(2 * kMaxFeaturePoints);
  pseudo_inverse_.resize(6, 2 * kMaxFeaturePoints);
  desired_cached_ = false;
  error_norm_ = 0.0;
  gain_ = params.gain;
  depth_fallbacks_ = 0;
  configured_ = true;
}

bool IbvsController::damped_pseudo_inverse(PseudoInverse& P) noexcept {
  // LᵀL = V Σ² Vᵀ, so L⁺_λ = V (Σ² + λ²)⁻¹ Σ Uᵀ = V (Σ² + λ²)⁻¹ Vᵀ Lᵀ.
  const Matrix6 gram = L_.transpose() * L_;
  if (!internal::all_finite(gram)) return false;
  eigen_.compute(gram, Eigen::ComputeEigenvectors);
  const Vector6& sigma2 = eigen_.eigenvalues();  // ascending
  const double sigma2_max = sigma2(5);
  if (!std::isfinite(sigma2_max)) return false;
  const double lambda2 = params_.damping * params_.damping * sigma2_max;  // λ = ρ σ_max
  const double cutoff = params_.singular_value_cutoff * std::sqrt(sigma2_max);
  Vector6 inverse = Vector6::Zero();
  for (Eigen::Index i = 0; i < 6; ++i) {
    const double s2 = std::max(sigma2(i), 0.0);
    if (std::sqrt(s2) > cutoff) inverse(i) = 1.0 / (s2 + lambda2);
  }
  const Matrix6& V = eigen_.eigenvectors();
  P.noalias() = (V * inverse.asDiagonal() * V.transpose()) * L_.transpose();
  return internal::all_finite(P);
}

bool IbvsController::same_as_cached_desired(const FeatureSet& desired) const noexcept {
  if (!desired_cached_ || desired.count != cached_desired_.count) return false;
  for (std::size_t i = 0; i < desired.count; ++i) {
    const PointFeature& a = desired.points[i];
    const PointFeature& b = cached_desired_.points[i];
    if (a.s != b.s || a.depth != b.depth) return false;
  }
  return true;
}

double IbvsController::scheduled_gain() const noexcept {
  if (params_.gain_near <= 0.0) return params_.gain;
  const double rows = static_cast<double>(error_.size());
  const double e_rms = error_norm_ / std::sqrt(0.5 * rows);  // per point
  return params_.gain -
         (params_.gain - params_.gain_near) * std::exp(-e_rms / params_.schedule_error);
}

ControlStatus IbvsController::update(const FeatureSet& current, const FeatureSet& desired,
                                     Twist& V_C) noexcept {
  V_C.setZero();
  depth_fallbacks_ = 0;
  if (!configured_) return ControlStatus::kNotConfigured;
  const std::size_t n = current.count;
  if (n != desired.count || n < params_.min_points || n > kMaxFeaturePoints) {
    return ControlStatus::kInsufficientFeatures;
  }
  const auto rows = static_cast<Eigen::Index>(2 * n);
  L_.resize(rows, 6);
  error_.resize(rows);
  const bool reuse_desired =
      params_.model == InteractionModel::kDesired && same_as_cached_desired(desired);
  for (std::size_t i = 0; i < n; ++i) {
    const PointFeature& now = current.points[i];
    const PointFeature& goal = desired.points[i];
    if (!internal::all_finite(now.s) || !internal::all_finite(goal.s) ||
        !std::isfinite(goal.depth) || !(goal.depth > 0.0)) {
      return ControlStatus::kStoppedNonFinite;
    }
    const auto r = static_cast<Eigen::Index>(2 * i);
    error_.segment<2>(r) = goal.s - now.s;  // f_des − f_act
    if (reuse_desired) continue;
    const bool depth_usable = std::isfinite(now.depth) && now.depth > 0.0;
    if (!depth_usable) ++depth_fallbacks_;
    const double Z = depth_usable ? now.depth : goal.depth;  // Z* where the image has no depth
    switch (params_.model) {
      case InteractionModel::kCurrent:
        L_.middleRows<2>(r) = point_interaction_matrix(now.s, Z);
        break;
      case InteractionModel::kDesired:
        L_.middleRows<2>(r) = point_interaction_matrix(goal.s, goal.depth);
        break;
      case InteractionModel::kMean:
        L_.middleRows<2>(r) = 0.5 * (point_interaction_matrix(now.s, Z) +
                                     point_interaction_matrix(goal.s, goal.depth));
        break;
    }
  }
  error_norm_ = error_.norm();
  gain_ = scheduled_gain();

  if (!reuse_desired) {
    desired_cached_ = false;
    if (!damped_pseudo_inverse(pseudo_inverse_)) return ControlStatus::kStoppedNonFinite;
    if (params_.model == InteractionModel::kDesired) {
      cached_desired_ = desired;
      desired_cached_ = true;
    }
  }
  V_C.noalias() = gain_ * (pseudo_inverse_ * error_);
  return internal::all_finite(V_C) ? ControlStatus::kOk : ControlStatus::kStoppedNonFinite;
}

}  // namespace maintbot::control
