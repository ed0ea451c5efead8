#include "maintbot/perception/work_piece_offset.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace maintbot::perception {
namespace {

// A rotation counts as the motion it makes at this lever (m), so that the information of a turn
// and of a shift compare; a direction of the joint fit is taken from the estimates only where
// they pin it with at least the information of kMinPinning correspondences. A cylinder's spin
// is pinned by nothing: the tank and its cap, with axes a fraction of a millimetre apart, gave
// a near-null direction that the solve turned by 7 degrees.
constexpr double kLever = 0.1;
constexpr double kMinPinning = 10.0;
// A component found in place, but away from the base's own fit by more than kConsistent (m, or
// its turn at kLever) in a direction the base pins well by itself (with the information of
// kWellPinned correspondences), has moved on its own within the displacement thresholds (the
// valve 3 mm and 2 degrees off its block) and says nothing about the work piece's offset.
constexpr double kWellPinned = 1000.0;
constexpr double kConsistent = 0.0015;

// [t; w] about c of an offset: p' = c + R(w)(p - c) + t.
Vector6 offset_about(const Pose& X, const Vector3& c) {
  const Eigen::AngleAxisd aa(X.linear());
  Vector6 x;
  x.head<3>() = X * c - c;
  x.tail<3>() = aa.angle() * aa.axis();
  return x;
}

}  // namespace

Pose fuse_offsets(const OffsetEstimate& own, std::span<const OffsetEstimate> others,
                  const Vector3& c) {
  Matrix6 M = Matrix6::Identity();  // J about c = M J about W's origin
  M.block<3, 3>(3, 0) = -skew(c);
  Vector6 d = Vector6::Ones();  // D: rotations as their motion at kLever
  d.tail<3>().setConstant(kLever);
  const auto scaled_information = [&](const Matrix6& A_W) {
    return Matrix6(d.cwiseInverse().asDiagonal() * M * A_W * M.transpose() *
                   d.cwiseInverse().asDiagonal());
  };
  const Vector6 y_own = d.cwiseProduct(offset_about(own.X_correction, c));
  Matrix6 A = scaled_information(own.information);
  const Eigen::SelfAdjointEigenSolver<Matrix6> own_eigen(A);
  Vector6 b = Vector6::Zero();
  for (const OffsetEstimate& e : others) {
    const Vector6 dy_k = d.cwiseProduct(offset_about(e.X_correction, c)) - y_own;
    bool consistent = true;
    for (Eigen::Index k = 0; k < 6; ++k) {
      if (own_eigen.eigenvalues()(k) >= kWellPinned &&
          std::abs(own_eigen.eigenvectors().col(k).dot(dy_k)) > kConsistent) {
        consistent = false;
      }
    }
    if (!consistent) continue;
    const Matrix6 A_k = scaled_information(e.information);
    A.noalias() += A_k;
    b.noalias() += A_k * dy_k;
  }
  if (b.isZero()) return own.X_correction;  // nothing to move it by
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(A);
  Vector6 dy = Vector6::Zero();
  for (Eigen::Index k = 0; k < 6; ++k) {
    const double lambda = eigen.eigenvalues()(k);
    if (lambda < kMinPinning) continue;
    const Vector6 v = eigen.eigenvectors().col(k);
    dy += v * (v.dot(b) / lambda);
  }
  return motion_about((y_own + dy).cwiseQuotient(d), c);
}

Pose motion_about(const Vector6& x, const Vector3& c) {
  Pose T = Pose::Identity();
  const double angle = x.tail<3>().norm();
  if (angle > 0.0) {
    T.linear() = Eigen::AngleAxisd(angle, x.tail<3>() / angle).toRotationMatrix();
  }
  T.translation() = c + x.head<3>() - T.linear() * c;
  return T;
}

}  // namespace maintbot::perception
