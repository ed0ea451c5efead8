#include "maintbot/perception/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "maintbot/core/error.hpp"

namespace maintbot::perception {
namespace {

octomap::point3d to_octomap(const Vector3& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// Parameter interval [t0, t1] of the ray p + t d inside the box (slab method); false if missed.
bool clip_ray(const Vector3& p, const Vector3& d, const Aabb& box, double& t0, double& t1) {
  t0 = 0.0;
  t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (p[k] < box.lower[k] || p[k] > box.upper[k]) return false;
      continue;
    }
    double a = (box.lower[k] - p[k]) / d[k];
    double b = (box.upper[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

// Calls f with the key of every leaf voxel whose centre lies in `area`.
template <typename F>
void for_each_key(const octomap::OcTree& tree, const Aabb& area, F&& f) {
  const octomap::OcTreeKey lo = tree.coordToKey(to_octomap(area.lower));
  const octomap::OcTreeKey hi = tree.coordToKey(to_octomap(area.upper));
  octomap::OcTreeKey key;
  for (unsigned x = lo[0]; x <= hi[0]; ++x) {
    for (unsigned y = lo[1]; y <= hi[1]; ++y) {
      for (unsigned z = lo[2]; z <= hi[2]; ++z) {
        key[0] = static_cast<octomap::key_type>(x);
        key[1] = static_cast<octomap::key_type>(y);
        key[2] = static_cast<octomap::key_type>(z);
        f(key);
      }
    }
  }
}

}  // namespace

VoxelMap::VoxelMap(VoxelMapOptions options)
    : options_(options), tree_(std::make_shared<octomap::OcTree>(options.resolution)) {
  if (!(options_.resolution > 0.0) || !(options_.max_range > 0.0)) {
    throw InputError({}, "voxel map resolution and range must be positive");
  }
}

void VoxelMap::insert(const PointCloud& cloud) {
  octomap::Pointcloud scan;
  scan.reserve(cloud.size());
  for (const Vector3& p : cloud.points_W) scan.push_back(to_octomap(p));
  // discretize: one ray per end voxel, the usual speed-up for dense depth images.
  tree_->insertPointCloud(scan, to_octomap(cloud.p_WO), options_.max_range, false, true);
  ++frames_;
}

void VoxelMap::clear(const Aabb& area) {
  const float free_log_odds = tree_->getClampingThresMinLog();
  for_each_key(*tree_, area,
               [&](const octomap::OcTreeKey& key) { tree_->setNodeValue(key, free_log_odds); });
}

void VoxelMap::clear(const Aabb& area, std::span<const Aabb> keep) {
  const float free_log_odds = tree_->getClampingThresMinLog();
  for_each_key(*tree_, area, [&](const octomap::OcTreeKey& key) {
    const octomap::point3d c = tree_->keyToCoord(key);
    const Vector3 p(c.x(), c.y(), c.z());
    for (const Aabb& k : keep) {
      if (k.contains(p)) return;
    }
    tree_->setNodeValue(key, free_log_odds);
  });
}

void VoxelMap::fill(const Aabb& area) {
  const float occupied_log_odds = tree_->getClampingThresMaxLog();
  for_each_key(*tree_, area,
               [&](const octomap::OcTreeKey& key) { tree_->setNodeValue(key, occupied_log_odds); });
}

VoxelState VoxelMap::state(const Vector3& p_W) const {
  const octomap::OcTreeNode* node = tree_->search(to_octomap(p_W));
  if (node == nullptr) return VoxelState::kUnknown;
  return tree_->isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree;
}

VoxelCounts VoxelMap::count(const Aabb& area) const {
  VoxelCounts counts;
  for_each_key(*tree_, area, [&](const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* node = tree_->search(key);
    if (node == nullptr) {
      ++counts.unknown;
    } else if (tree_->isNodeOccupied(node)) {
      ++counts.occupied;
    } else {
      ++counts.free;
    }
  });
  return counts;
}

std::size_t VoxelMap::expected_unknown(const Pose& X_WC, const robot::CameraIntrinsics& K,
                                       const Aabb& area, int pixel_stride) const {
  const int stride = std::max(pixel_stride, 1);
  const Vector3 p_WO = X_WC.translation();
  octomap::KeySet seen;
  octomap::KeyRay ray;
  for (int v = stride / 2; v < K.height; v += stride) {
    for (int u = stride / 2; u < K.width; u += stride) {
      const Vector3 d_W =
          (X_WC.linear() * normalize(K, Eigen::Vector2d(u, v)).homogeneous()).normalized();
      double t0 = 0.0;
      double t1 = 0.0;
      if (!clip_ray(p_WO, d_W, area, t0, t1) || t0 > options_.max_range) continue;
      const double t_end = std::min(t1, options_.max_range);
      // Walk from the camera: something occupied in front of the area occludes it too.
      if (!tree_->computeRayKeys(to_octomap(p_WO), to_octomap(p_WO + t_end * d_W), ray)) continue;
      for (const octomap::OcTreeKey& key : ray) {
        const octomap::OcTreeNode* node = tree_->search(key);
        if (node != nullptr && tree_->isNodeOccupied(node)) break;
        if (node != nullptr) continue;
        const octomap::point3d c = tree_->keyToCoord(key);
        if (area.contains(Vector3(c.x(), c.y(), c.z()))) seen.insert(key);
      }
    }
  }
  return seen.size();
}

}  // namespace maintbot::perception
