// Depth images to point clouds in the world frame. The camera frame C is the optical frame of
// robot::RgbdImage (x right, y down, z along the optical axis); a pixel (u, v) with metric depth z
// is p_C = (z (u - cx) / fx, z (v - cy) / fy, z) and p_W = X_WC p_C.
#pragma once

#include <cstdint>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::perception {

struct DepthToCloudOptions {
  int stride = 1;           // take every stride-th pixel in u and v
  double min_range = 0.05;  // m of depth below which a pixel is ignored
  double max_range = 2.0;   // m of depth beyond which a pixel is ignored
  // Normals from the cross product of neighbours normal_baseline pixels away; a pair whose depths
  // differ by more than normal_max_jump (m) straddles an edge and gives no normal.
  int normal_baseline = 3;
  double normal_max_jump = 0.01;
};

// Points seen by one camera, in W, with the sensor origin the rays came from.
struct PointCloud {
  Vector3 p_WO = Vector3::Zero();  // camera origin
  std::vector<Vector3> points_W;
  // Unit normals facing the camera, or zero where none could be estimated (edges, borders).
  std::vector<Vector3> normals_W;

  [[nodiscard]] std::size_t size() const { return points_W.size(); }
};

[[nodiscard]] PointCloud depth_to_cloud(const robot::RgbdImage& image,
                                        const DepthToCloudOptions& options = {});

// Adds zero-mean Gaussian noise of sigma_m to every valid depth (the simulated sensor noise of a
// structured-light camera); seeded, so a scene is reproducible.
void add_depth_noise(robot::RgbdImage& image, double sigma_m, std::uint64_t seed);

// Pixel of a camera-frame point, false when behind the camera or outside the image.
[[nodiscard]] bool project(const robot::CameraIntrinsics& K, const Vector3& p_C, int& u, int& v);

}  // namespace maintbot::perception
