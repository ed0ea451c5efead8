// The one camera model of maintbot (issue 16): pinhole intrinsics in pixels and the projections
// between the camera frame C (optical frame: x right, y down, z along the optical axis) and the
// image, used by perception, control, skills and the simulated cell alike.
#pragma once

#include <Eigen/Core>

#include "maintbot/core/pose.hpp"

namespace maintbot {

// (u, v) = (fx x/z + cx, fy y/z + cy); width and height in pixels (0: not a real camera yet).
struct CameraIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  int width = 0;
  int height = 0;
};

// The image point of p_C (z > 0 is the caller's to ensure).
[[nodiscard]] inline Eigen::Vector2d project(const CameraIntrinsics& K, const Vector3& p_C) {
  return {K.fx * p_C.x() / p_C.z() + K.cx, K.fy * p_C.y() / p_C.z() + K.cy};
}

// Normalized image coordinates (x/z, y/z) of p_C (z > 0 is the caller's to ensure).
[[nodiscard]] inline Eigen::Vector2d project_normalized(const Vector3& p_C) {
  return {p_C.x() / p_C.z(), p_C.y() / p_C.z()};
}

// Normalized image coordinates (x/z, y/z) of the pixel (u, v).
[[nodiscard]] inline Eigen::Vector2d normalize(const CameraIntrinsics& K,
                                               const Eigen::Vector2d& uv) {
  return {(uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy};
}

// The point at depth z (along the optical axis) that (u, v) sees.
[[nodiscard]] inline Vector3 back_project(const CameraIntrinsics& K, const Eigen::Vector2d& uv,
                                          double z) {
  return {z * (uv.x() - K.cx) / K.fx, z * (uv.y() - K.cy) / K.fy, z};
}

[[nodiscard]] inline bool in_image(const CameraIntrinsics& K, const Eigen::Vector2d& uv) {
  return uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < K.width && uv.y() < K.height;
}

}  // namespace maintbot
