#include "maintbot/control/ibvs_controller.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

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

TEST(IbvsController, DegeneratePointsGiveBoundedTwist) {
  // Four coincident points: L has rank 2. The damped pseudo-inverse caps every gain at 1/(2λ).
  FeatureSet current;
  FeatureSet desired;
  for (int i = 0; i < 4; ++i) {
    current.push_back({Eigen::Vector2d(0.1, 0.1), 0.5});
    desired.push_back({Eigen::Vector2d(0.0, 0.0), 0.5});
  }
  IbvsController controller;
  const IbvsParams params;
  controller.configure(params);
  Twist V_C;
  ASSERT_EQ(controller.update(current, desired, V_C), ControlStatus::kOk);
  EXPECT_TRUE(V_C.allFinite());
  EXPECT_LE(V_C.norm(), params.gain * controller.feature_error_norm() / (2.0 * params.damping));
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
  current.points[1].depth = 0.0;
  EXPECT_EQ(controller.update(current, desired, V_C), ControlStatus::kStoppedNonFinite);
  current.points[1].depth = 0.5;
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
  params.min_points = 2;
  EXPECT_THROW(controller.configure(params), InputError);
}

}  // namespace
}  // namespace maintbot::control
