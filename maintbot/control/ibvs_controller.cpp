#include "maintbot/control/ibvs_controller.hpp"

#include <Eigen/SVD>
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
  internal::require_non_negative(params.damping, kComponent, "damping");
  internal::require_non_negative(params.singular_value_cutoff, kComponent, "singular_value_cutoff");
  if (params.min_points < 3 || params.min_points > kMaxFeaturePoints) {
    internal::throw_config_error(kComponent, "min_points must be within [3, 8]");
  }
  params_ = params;
  L_.resize(2 * kMaxFeaturePoints, 6);
  error_.resize(2 * kMaxFeaturePoints);
  error_norm_ = 0.0;
  configured_ = true;
}

ControlStatus IbvsController::update(const FeatureSet& current, const FeatureSet& desired,
                                     Twist& V_C) noexcept {
  V_C.setZero();
  if (!configured_) return ControlStatus::kNotConfigured;
  const std::size_t n = current.count;
  if (n != desired.count || n < params_.min_points || n > kMaxFeaturePoints) {
    return ControlStatus::kInsufficientFeatures;
  }
  const auto rows = static_cast<Eigen::Index>(2 * n);
  L_.resize(rows, 6);
  error_.resize(rows);
  for (std::size_t i = 0; i < n; ++i) {
    const PointFeature& now = current.points[i];
    const PointFeature& goal = desired.points[i];
    if (!internal::all_finite(now.s) || !internal::all_finite(goal.s) ||
        !std::isfinite(now.depth) || !std::isfinite(goal.depth) || !(now.depth > 0.0) ||
        !(goal.depth > 0.0)) {
      return ControlStatus::kStoppedNonFinite;
    }
    const auto r = static_cast<Eigen::Index>(2 * i);
    switch (params_.model) {
      case InteractionModel::kCurrent:
        L_.middleRows<2>(r) = point_interaction_matrix(now.s, now.depth);
        break;
      case InteractionModel::kDesired:
        L_.middleRows<2>(r) = point_interaction_matrix(goal.s, goal.depth);
        break;
      case InteractionModel::kMean:
        L_.middleRows<2>(r) = 0.5 * (point_interaction_matrix(now.s, now.depth) +
                                     point_interaction_matrix(goal.s, goal.depth));
        break;
    }
    error_.segment<2>(r) = goal.s - now.s;  // f_des − f_act
  }
  error_norm_ = error_.norm();

  // Damped pseudo-inverse: V_C = k · Σ σ_i/(σ_i² + λ²) · v_i u_iᵀ e. Full U: Eigen offers thin
  // U only for matrices with a run-time column count; with fixed capacity it needs no heap.
  svd_.compute(L_, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sigma = svd_.singularValues();
  const double sigma_max = sigma(0);
  if (!std::isfinite(sigma_max)) return ControlStatus::kStoppedNonFinite;
  const double lambda2 = params_.damping * params_.damping;
  Vector6 projected = Vector6::Zero();
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const double s = sigma(i);
    if (!(s > params_.singular_value_cutoff * sigma_max)) continue;
    projected(i) = s / (s * s + lambda2) * svd_.matrixU().col(i).dot(error_);
  }
  V_C = params_.gain * (svd_.matrixV() * projected);
  return internal::all_finite(V_C) ? ControlStatus::kOk : ControlStatus::kStoppedNonFinite;
}

}  // namespace maintbot::control
