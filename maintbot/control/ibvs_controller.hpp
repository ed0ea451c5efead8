// R_IBVS, image-based visual servoing with point features, eq. (16):
//   u_IBVS = k_ibvs · (J_fᵀ J_f)⁻¹ J_fᵀ · (f_des − f_act),
// J_f the stacked interaction matrices (feature Jacobians) of the points, u_IBVS the camera twist.
// The paper's (J_fᵀ J_f)⁻¹ J_fᵀ is computed as a pseudo-inverse with damping of small singular
// values, so a degenerate point configuration gives a bounded twist, not a blow-up. The gain may
// follow a schedule in the feature error (ViSP's vpAdaptiveGain form), high far from the goal and
// low near it, where the image noise, not the error, drives the twist.
#pragma once

#include <Eigen/Eigenvalues>
#include <array>
#include <cstddef>

#include "maintbot/control/control_status.hpp"
#include "maintbot/core/pose.hpp"

namespace maintbot::control {

inline constexpr std::size_t kMaxFeaturePoints = 8;

// One point feature: normalized image coordinates s = (x, y) = (X/Z, Y/Z) of the point (X, Y, Z)
// in the camera frame C (z along the optical axis), and its depth Z in metres (from the RGB-D
// camera, or an estimate).
struct PointFeature {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  double depth = 1.0;
};

// A fixed-capacity set of point features, so it can be copied in the control cycle.
struct FeatureSet {
  std::array<PointFeature, kMaxFeaturePoints> points{};
  std::size_t count = 0;

  // Appends a point; false (and no change) when full.
  bool push_back(const PointFeature& point) noexcept {
    if (count >= kMaxFeaturePoints) return false;
    points[count++] = point;
    return true;
  }
};

// Features are in normalized image coordinates: core's camera model (core/camera.hpp)
// normalizes pixels.

// Interaction matrix L of a point with normalized coordinates s and depth Z: ṡ = L · V_C for the
// camera twist V_C = [v; ω] expressed in C, the point fixed in the world (Chaumette & Hutchinson,
// "Visual servo control I", eq. (11)):
//   [ −1/Z    0    x/Z   x·y    −(1+x²)   y ]
//   [   0   −1/Z   y/Z  1+y²     −x·y    −x ]
[[nodiscard]] Eigen::Matrix<double, 2, 6> point_interaction_matrix(const Eigen::Vector2d& s,
                                                                   double depth) noexcept;

// Which depth and coordinates the interaction matrix is evaluated at.
enum class InteractionModel {
  kCurrent,  // L(s, Z): measured features and depth (the RGB-D camera gives Z each frame)
  kDesired,  // L(s*, Z*): constant, from the goal view
  kMean,     // (L(s, Z) + L(s*, Z*)) / 2
};

struct IbvsParams {
  double gain = 0.125;  // k_ibvs of eq. (16), 1/s (paper: 0.125); far from the goal if scheduled
  // Gain schedule k(e) = gain − (gain − gain_near) · exp(−e / schedule_error), e the RMS feature
  // error per point (normalized coordinates): gain_near at e = 0, gain far away. 0 turns it off.
  double gain_near = 0.0;
  double schedule_error = 0.02;
  InteractionModel model = InteractionModel::kCurrent;
  // ρ: singular values σ get σ/(σ² + λ²) instead of 1/σ, λ = ρ · σ_max, so the damping scales
  // with L (a point set 10x nearer has a 10x larger L) and caps every gain at 1/(2λ).
  double damping = 1e-3;
  double singular_value_cutoff = 1e-9;  // σ/σ_max below this is dropped altogether
  std::size_t min_points = 3;           // 3 points are the minimum for 6 DoF; the paper uses 4
};

class IbvsController {
 public:
  // Throws InputError for a non-positive or non-finite gain, negative damping or cutoff, or
  // min_points outside [3, kMaxFeaturePoints].
  void configure(const IbvsParams& params);

  // eq. (16): camera twist V_C (in C, about C's origin) that drives `current` to `desired`.
  // Both sets list the same points in the same order. A current point without a usable depth
  // (non-positive or non-finite: a hole in the depth image) is evaluated at its goal depth Z*.
  // Returns kInsufficientFeatures (and a zero twist) when the counts differ or fall below
  // min_points, kStoppedNonFinite for non-finite coordinates or a non-positive goal depth.
  [[nodiscard]] ControlStatus update(const FeatureSet& current, const FeatureSet& desired,
                                     Twist& V_C) noexcept;

  // Norm of the feature error f_des − f_act, stacked [x1 y1 x2 y2 ...], of the last update.
  [[nodiscard]] double feature_error_norm() const noexcept { return error_norm_; }
  // The gain k(e) and the number of points evaluated at Z*, of the last update.
  [[nodiscard]] double last_gain() const noexcept { return gain_; }
  [[nodiscard]] std::size_t depth_fallbacks() const noexcept { return depth_fallbacks_; }
  [[nodiscard]] const IbvsParams& params() const noexcept { return params_; }

 private:
  using StackedJacobian =
      Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::ColMajor, 2 * kMaxFeaturePoints, 6>;
  using StackedVector =
      Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 2 * kMaxFeaturePoints, 1>;
  using PseudoInverse =
      Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, 2 * kMaxFeaturePoints>;

  // P = V · diag(1/(σ² + λ²)) · Vᵀ · Lᵀ, the damped pseudo-inverse of L_, from the eigen-
  // decomposition of the 6x6 LᵀL (σ² and V; L's left singular vectors are never needed).
  [[nodiscard]] bool damped_pseudo_inverse(PseudoInverse& P) noexcept;
  [[nodiscard]] bool same_as_cached_desired(const FeatureSet& desired) const noexcept;
  [[nodiscard]] double scheduled_gain() const noexcept;

  IbvsParams params_;
  bool configured_ = false;
  // Sized for kMaxFeaturePoints in configure(); update() only resizes within that capacity.
  StackedJacobian L_;
  StackedVector error_;
  PseudoInverse pseudo_inverse_;
  Eigen::SelfAdjointEigenSolver<Matrix6> eigen_;
  // kDesired: L(s*, Z*) is constant while the goal is; its pseudo-inverse is kept with the goal.
  FeatureSet cached_desired_;
  bool desired_cached_ = false;
  double error_norm_ = 0.0;
  double gain_ = 0.0;
  std::size_t depth_fallbacks_ = 0;
};

}  // namespace maintbot::control
