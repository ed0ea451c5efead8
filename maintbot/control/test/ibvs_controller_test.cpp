#include "maintbot/control/ibvs_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <random>
#include <utility>

#include "maintbot/core/camera.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::control {
namespace {

// Pose of the camera after holding the body twist V_C (in C) for dt.
Pose move_camera(const Pose& X_WC, const Twist& V_C, double dt) {
  Pose step = Pose::Identity();
  const Vector3 w = V_C.tail<3>() * dt;
  if (w.norm() > 0.0) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
  step.translation() = V_C.head<3>() * dt;
  return X_WC * step;
}

PointFeature project(const Pose& X_WC, const Vector3& p_WP) {
  const Vector3 p_CP = X_WC.inverse() * p_WP;
  return {Eigen::Vector2d(p_CP.x() / p_CP.z(), p_CP.y() / p_CP.z()), p_CP.z()};
}

TEST(IbvsController, InteractionMatrixMatchesFiniteDifferences) {
  // ṡ = L·V_C: move the camera by ±h along each twist direction and difference the projection.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2);
  std::uniform_real_distribution<double> depth(0.2, 1.5);
  constexpr double kH = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 p_WP(lateral(rng), lateral(rng), depth(rng));
    const Pose X_WC = Pose::Identity();
    const PointFeature f = project(X_WC, p_WP);
    const Eigen::Matrix<double, 2, 6> L = point_interaction_matrix(f.s, f.depth);
    for (int j = 0; j < 6; ++j) {
      const Twist xi = Twist::Unit(j);
      const Eigen::Vector2d plus = project(move_camera(X_WC, xi, kH), p_WP).s;
      const Eigen::Vector2d minus = project(move_camera(X_WC, xi, -kH), p_WP).s;
      const Eigen::Vector2d numeric = (plus - minus) / (2.0 * kH);
      // Central differences: O(h²) ≈ 1e-12 truncation, 1e-16/h ≈ 1e-10 round-off.
      EXPECT_LT((numeric - L.col(j)).norm(), 1e-7) << "column " << j << " trial " << trial;
    }
  }
}

struct ServoResult {
  double final_position_error = 0.0;  // m
  double final_rotation_error = 0.0;  // rad
};

// Kinematic eye-in-hand simulation at the paper's 20 Hz vision rate: four points on a 0.15 m
// square 0.4 m in front of the goal camera (the goal is the identity pose; the square spans 225 px
// of the 640 px image), pixel noise added to every image, exact depth from the RGB-D camera.
ServoResult servo(const Vector3& start_offset, double pixel_noise, double duration, unsigned seed) {
  const std::array<Vector3, 4> points{Vector3(-0.075, -0.075, 0.4), Vector3(0.075, -0.075, 0.4),
                                      Vector3(0.075, 0.075, 0.4), Vector3(-0.075, 0.075, 0.4)};
  const CameraIntrinsics K{600.0, 600.0, 320.0, 240.0, 640, 480};
  FeatureSet desired;
  for (const Vector3& p : points) desired.push_back(project(Pose::Identity(), p));

  IbvsController controller;
  controller.configure(IbvsParams{});  // k = 0.125 (paper)
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, pixel_noise);
  constexpr double kT = 1.0 / 20.0;
  Pose X_WC = Pose::Identity();
  X_WC.translation() = start_offset;
  const int steps = static_cast<int>(duration / kT);
  for (int k = 0; k < steps; ++k) {
    FeatureSet current;
    for (const Vector3& p : points) {
      PointFeature f = project(X_WC, p);
      const Eigen::Vector2d uv(K.fx * f.s.x() + K.cx + noise(rng),
                               K.fy * f.s.y() + K.cy + noise(rng));
      f.s = maintbot::normalize(K, uv);
      current.push_back(f);
    }
    Twist V_C;
    EXPECT_EQ(controller.update(current, desired, V_C), ControlStatus::kOk);
    X_WC = move_camera(X_WC, V_C, kT);
  }
  return {X_WC.translation().norm(), Eigen::AngleAxisd(X_WC.linear()).angle()};
}

// The four start offsets of Fig. 6 (right), 0.05 m each; the paper does not give their
// directions, so we take +x, -y, +z (toward the target) and the diagonal (1, 1, -1)/√3.
std::array<Vector3, 4> figure6_offsets() {
  return {Vector3(0.05, 0.0, 0.0), Vector3(0.0, -0.05, 0.0), Vector3(0.0, 0.0, 0.05),
          Vector3(1.0, 1.0, -1.0).normalized() * 0.05};
}

TEST(IbvsController, ConvergesFromFigure6OffsetsWithPixelNoise) {
  // With k = 0.125 the error decays like e^{-k t}: 50 mm → 1.2 mm takes ln(50/1.2)/k = 30 s;
  // 60 s leaves e^{-7.5} · 50 mm = 0.03 mm plus the noise floor. The floor is set by the
  // ambiguity of a lateral shift against a tilt (both move the image alike): with this square
  // 32 seeded runs ended at 0.41 mm mean, 0.84 mm worst (a 0.1 m square: 0.89 mm mean, 1.8 mm
  // worst; the point at the square's centre stays within 0.1 mm either way). The paper reports a
  // mean accuracy of 1.2 mm: every start must end below it.
  unsigned seed = 100;
  for (const Vector3& offset : figure6_offsets()) {
    const ServoResult r = servo(offset, 0.5, 60.0, seed++);
    EXPECT_LT(r.final_position_error, 0.0012) << offset.transpose();
    EXPECT_LT(r.final_rotation_error, 0.005) << offset.transpose();
  }
}

TEST(IbvsController, ConvergesExponentiallyWithoutNoise) {
  // Noise-free, the feature error decays like e^{-k t}, and so does the pose error near the goal:
  // after 60 s, 50 mm · e^{-7.5} = 28 µm. Allow a factor 2 for the nonlinearity far from it.
  for (const Vector3& offset : figure6_offsets()) {
    const ServoResult r = servo(offset, 0.0, 60.0, 1);
    EXPECT_LT(r.final_position_error, 2.0 * 0.05 * std::exp(-0.125 * 60.0)) << offset.transpose();
    // And it is not faster than the law allows: the gain really is 0.125 (e^{-0.125·20} = 8 %).
    const ServoResult early = servo(offset, 0.0, 20.0, 1);
    EXPECT_GT(early.final_position_error, 0.5 * 0.05 * std::exp(-0.125 * 20.0));
  }
}

// Reference: the damped pseudo-inverse of eq. (16) from a full SVD, V = k Σ σ/(σ² + λ²) v uᵀ e
// with λ = ρ σ_max.
Twist reference_twist(const FeatureSet& current, const FeatureSet& desired, double gain,
                      double rho) {
  const auto n = static_cast<Eigen::Index>(current.count);
  Eigen::MatrixXd L(2 * n, 6);
  Eigen::VectorXd e(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const PointFeature& f = current.points[static_cast<std::size_t>(i)];
    L.middleRows<2>(2 * i) = point_interaction_matrix(f.s, f.depth);
    e.segment<2>(2 * i) = desired.points[static_cast<std::size_t>(i)].s - f.s;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(L, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const double lambda = rho * svd.singularValues()(0);
  Twist V = Twist::Zero();
  for (Eigen::Index i = 0; i < 6; ++i) {
    const double s = svd.singularValues()(i);
    V += s / (s * s + lambda * lambda) * svd.matrixU().col(i).dot(e) * svd.matrixV().col(i);
  }
  return gain * V;
}

// Four random points in front of the camera, and a goal a few centimetres of image away.
std::pair<FeatureSet, FeatureSet> random_features(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> lateral(-spread, spread);
  std::uniform_real_distribution<double> depth(0.2, 1.0);
  std::uniform_real_distribution<double> shift(-0.05, 0.05);
  FeatureSet current;
  FeatureSet desired;
  for (int i = 0; i < 4; ++i) {
    const PointFeature f{Eigen::Vector2d(lateral(rng), lateral(rng)), depth(rng)};
    current.push_back(f);
    desired.push_back({f.s + Eigen::Vector2d(shift(rng), shift(rng)), f.depth});
  }
  return {current, desired};
}

TEST(IbvsController, MatchesTheDampedSvdPseudoInverseInEveryModelOfDamping) {
  // The law solves through the eigen-decomposition of LᵀL; it must equal the SVD formula, for
  // well-spread points and for points 1e-3 apart (σ_min near λ, where the damping acts).
  for (const double rho : {1e-3, 1e-2, 0.1}) {
    for (const double spread : {0.3, 1e-3}) {
      for (unsigned seed = 1; seed <= 20; ++seed) {
        std::mt19937 rng(seed);
        const auto [current, desired] = random_features(rng, spread);
        IbvsParams params;
        params.damping = rho;
        IbvsController controller;
        controller.configure(params);
        Twist V_C;
        ASSERT_EQ(controller.update(current, desired, V_C), ControlStatus::kOk);
        const Twist expected = reference_twist(current, desired, params.gain, rho);
        EXPECT_LT((V_C - expected).norm(), 1e-8 * (1.0 + expected.norm()))
            << "rho " << rho << " spread " << spread << " seed " << seed;
      }
    }
  }
}

TEST(IbvsController, DegeneratePointsGiveATwistBoundedByTheScaledDamping) {
  // Four coincident points: L has rank 2. σ/(σ² + λ²) ≤ 1/(2λ) with λ = ρ σ_max, σ_max the
  // largest singular value of L (2x that of one point's 2x6 matrix, the point stacked 4 times).
  for (const double depth : {0.05, 0.5, 5.0}) {
    FeatureSet current;
    FeatureSet desired;
    for (int i = 0; i < 4; ++i) {
      current.push_back({Eigen::Vector2d(0.1, 0.1), depth});
      desired.push_back({Eigen::Vector2d(0.0, 0.0), depth});
    }
    IbvsController controller;
    const IbvsParams params;
    controller.configure(params);
    Twist V_C;
    ASSERT_EQ(controller.update(current, desired, V_C), ControlStatus::kOk);
    const Eigen::JacobiSVD<Eigen::Matrix<double, 2, 6>> one(
        point_interaction_matrix(Eigen::Vector2d(0.1, 0.1), depth));
    const double sigma_max = 2.0 * one.singularValues()(0);
    const double bound =
        params.gain * controller.feature_error_norm() / (2.0 * params.damping * sigma_max);
    EXPECT_TRUE(V_C.allFinite());
    EXPECT_LE(V_C.norm(), bound * (1.0 + 1e-9)) << "depth " << depth;
    // And it is the SVD formula, not just bounded.
    EXPECT_LT((V_C - reference_twist(current, desired, params.gain, params.damping)).norm(),
              1e-8 * bound);
  }
}

TEST(IbvsController, APointWithoutDepthIsEvaluatedAtItsGoalDepth) {
  // A hole in the depth image (0 or NaN) for one point: the law uses Z* for that point alone,
  // giving exactly the twist of the same features with that depth set to Z*.
  for (const double missing : {0.0, -0.1, std::nan("")}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      std::mt19937 rng(seed);
      auto [current, desired] = random_features(rng, 0.3);
      const std::size_t hole = seed % 4;
      desired.points[hole].depth = 0.7;
      FeatureSet with_goal_depth = current;
      with_goal_depth.points[hole].depth = 0.7;
      current.points[hole].depth = missing;
      IbvsController controller;
      controller.configure(IbvsParams{});
      Twist V_C;
      ASSERT_EQ(controller.update(current, desired, V_C), ControlStatus::kOk);
      EXPECT_EQ(controller.depth_fallbacks(), 1u);
      Twist expected;
      ASSERT_EQ(controller.update(with_goal_depth, desired, expected), ControlStatus::kOk);
      EXPECT_EQ(controller.depth_fallbacks(), 0u);
      EXPECT_LT((V_C - expected).norm(), 1e-12 * expected.norm()) << missing << " " << seed;
    }
  }
}

TEST(IbvsController, DesiredModelReusesItsPseudoInverseOnlyWhileTheGoalHolds) {
  // kDesired caches L(s*, Z*)⁺: each call must equal a fresh controller's, also after the goal
  // changes (the cache must follow it).
  std::mt19937 rng(7);
  IbvsParams params;
  params.model = InteractionModel::kDesired;
  IbvsController kept;
  kept.configure(params);
  for (int goal = 0; goal < 3; ++goal) {
    const auto [first, desired] = random_features(rng, 0.3);
    for (int k = 0; k < 4; ++k) {
      const auto [current, unused] = random_features(rng, 0.3);
      IbvsController fresh;
      fresh.configure(params);
      Twist V_kept;
      Twist V_fresh;
      ASSERT_EQ(kept.update(current, desired, V_kept), ControlStatus::kOk);
      ASSERT_EQ(fresh.update(current, desired, V_fresh), ControlStatus::kOk);
      EXPECT_EQ(V_kept, V_fresh) << "goal " << goal << " call " << k;
    }
  }
}

TEST(IbvsController, GainFollowsItsScheduleInTheRmsFeatureError) {
  // k(e) = k∞ − (k∞ − k0) exp(−e/e0): k0 at e = 0, k∞ − (k∞ − k0)/e at e = e0, → k∞ far away.
  IbvsParams params;
  params.gain = 1.5;
  params.gain_near = 0.1;
  params.schedule_error = 0.02;
  IbvsController controller;
  controller.configure(params);
  FeatureSet desired;
  for (int i = 0; i < 4; ++i) desired.push_back({Eigen::Vector2d(0.1 * i - 0.15, 0.05 * i), 0.4});
  for (const double e_rms : {0.0, 0.02, 0.5}) {
    FeatureSet current = desired;
    // Each point off by e_rms along x: the RMS error per point is e_rms.
    for (std::size_t i = 0; i < 4; ++i) current.points[i].s.x() += e_rms;
    Twist V_C;
    ASSERT_EQ(controller.update(current, desired, V_C), ControlStatus::kOk);
    const double expected = 1.5 - 1.4 * std::exp(-e_rms / 0.02);
    EXPECT_NEAR(controller.last_gain(), expected, 1e-12) << e_rms;
    // The twist is the scheduled gain times the unit-gain law.
    IbvsParams unit = params;
    unit.gain = 1.0;
    unit.gain_near = 0.0;
    IbvsController reference;
    reference.configure(unit);
    Twist V_unit;
    ASSERT_EQ(reference.update(current, desired, V_unit), ControlStatus::kOk);
    EXPECT_LT((V_C - expected * V_unit).norm(), 1e-12 + 1e-12 * V_unit.norm());
  }
}

TEST(IbvsController, RejectsMismatchedOrInvalidFeatures) {
  IbvsController controller;
  controller.configure(IbvsParams{});
  FeatureSet current;
  FeatureSet desired;
  for (int i = 0; i < 4; ++i) {
    current.push_back({Eigen::Vector2d(0.01 * i, 0.0), 0.5});
    desired.push_back({Eigen::Vector2d(0.0, 0.01 * i), 0.5});
  }
  desired.count = 3;
  Twist V_C = Twist::Ones();
  EXPECT_EQ(controller.update(current, desired, V_C), ControlStatus::kInsufficientFeatures);
  EXPECT_TRUE(V_C.isZero());
  desired.count = 4;
  desired.points[1].depth = 0.0;  // the goal's depth has no fallback
  EXPECT_EQ(controller.update(current, desired, V_C), ControlStatus::kStoppedNonFinite);
  desired.points[1].depth = 0.5;
  current.points[2].s.x() = std::nan("");
  EXPECT_EQ(controller.update(current, desired, V_C), ControlStatus::kStoppedNonFinite);
  EXPECT_TRUE(V_C.isZero());
}

TEST(IbvsController, RejectsInvalidParameters) {
  IbvsController controller;
  IbvsParams params;
  params.gain = -0.125;
  EXPECT_THROW(controller.configure(params), InputError);
  params = IbvsParams{};
  params.damping = std::nan("");
  EXPECT_THROW(controller.configure(params), InputError);
  params = IbvsParams{};
  params.gain_near = -0.1;
  EXPECT_THROW(controller.configure(params), InputError);
  params = IbvsParams{};
  params.schedule_error = 0.0;
  EXPECT_THROW(controller.configure(params), InputError);
  params = IbvsParams{};
  params.min_points = 2;
  EXPECT_THROW(controller.configure(params), InputError);
}

}  // namespace
}  // namespace maintbot::control
