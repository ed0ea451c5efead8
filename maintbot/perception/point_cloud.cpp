#include "maintbot/perception/point_cloud.hpp"

#include <cmath>
#include <random>

namespace maintbot::perception {
namespace {

// Pixel (u, v) covers [u, u + 1) x [v, v + 1) of the image plane's (fx x/z + cx, fy y/z + cy)
// coordinates (the renderer's convention: cx = width / 2 is the optical axis, between two
// pixels); its ray goes through its centre. Taking u itself put every point half a pixel off
// (0.7 mm at 0.3 m), the same way in every view.
Vector3 back_project_pixel(const robot::CameraIntrinsics& K, double u, double v, double z) {
  return back_project(K, Eigen::Vector2d(u + 0.5, v + 0.5), z);
}

}  // namespace

bool project(const robot::CameraIntrinsics& K, const Vector3& p_C, int& u, int& v) {
  if (p_C.z() <= 1e-6) return false;
  const Eigen::Vector2d uv = maintbot::project(K, p_C);
  u = static_cast<int>(std::floor(uv.x()));
  v = static_cast<int>(std::floor(uv.y()));
  return u >= 0 && v >= 0 && u < K.width && v < K.height;
}

PointCloud depth_to_cloud(const robot::RgbdImage& image, const DepthToCloudOptions& options) {
  const robot::CameraIntrinsics& K = image.intrinsics;
  const int stride = std::max(options.stride, 1);
  const int b = std::max(options.normal_baseline, 1);
  PointCloud cloud;
  cloud.p_WO = image.X_WC.translation();
  cloud.points_W.reserve(static_cast<std::size_t>(K.width / stride + 1) *
                         static_cast<std::size_t>(K.height / stride + 1));
  cloud.normals_W.reserve(cloud.points_W.capacity());
  auto depth = [&](int u, int v) -> double {
    if (u < 0 || v < 0 || u >= K.width || v >= K.height) return 0.0;
    return image.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(K.width) +
                         static_cast<std::size_t>(u)];
  };
  auto valid = [&](double z) { return z >= options.min_range && z <= options.max_range; };
  const Rotation& R_WC = image.X_WC.linear();
  for (int v = 0; v < K.height; v += stride) {
    for (int u = 0; u < K.width; u += stride) {
      const double z = depth(u, v);
      if (!valid(z)) continue;
      const Vector3 p_C = back_project_pixel(K, u, v, z);
      Vector3 n_W = Vector3::Zero();
      const double zr = depth(u + b, v);
      const double zl = depth(u - b, v);
      const double zd = depth(u, v + b);
      const double zu = depth(u, v - b);
      const double jump = options.normal_max_jump;
      if (valid(zr) && valid(zl) && valid(zd) && valid(zu) && std::abs(zr - z) < jump &&
          std::abs(zl - z) < jump && std::abs(zd - z) < jump && std::abs(zu - z) < jump) {
        const Vector3 du = back_project_pixel(K, u + b, v, zr) - back_project_pixel(K, u - b, v, zl);
        const Vector3 dv = back_project_pixel(K, u, v + b, zd) - back_project_pixel(K, u, v - b, zu);
        Vector3 n_C = du.cross(dv);
        if (n_C.norm() > 1e-12) {
          n_C.normalize();
          if (n_C.dot(p_C) > 0.0) n_C = -n_C;  // face the camera
          n_W = R_WC * n_C;
        }
      }
      cloud.points_W.push_back(image.X_WC * p_C);
      cloud.normals_W.push_back(n_W);
    }
  }
  return cloud;
}

void add_depth_noise(robot::RgbdImage& image, double sigma_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  for (float& z : image.depth_m) {
    if (z > 0.0f) z = static_cast<float>(z + noise(rng));
  }
}

}  // namespace maintbot::perception
