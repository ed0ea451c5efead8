// An OctoMap occupancy map of the cell built from depth frames: every point of a frame marks its
// voxel occupied and every voxel its ray crossed free (OctoMap's log-odds update with the sensor
// origin). Voxels no ray has touched stay unknown, which is what next-best-view looks for and what
// the path planner treats as free (fcl::OcTree collides only with occupied voxels).
#pragma once

#include <octomap/OcTree.h>

#include <cstddef>
#include <memory>
#include <span>

#include "maintbot/core/pose.hpp"
#include "maintbot/perception/point_cloud.hpp"
#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::perception {

// An axis-aligned box in W.
struct Aabb {
  Vector3 lower = Vector3::Zero();
  Vector3 upper = Vector3::Zero();

  [[nodiscard]] bool contains(const Vector3& p) const {
    return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
  }
};

enum class VoxelState { kUnknown, kFree, kOccupied };

struct VoxelCounts {
  std::size_t occupied = 0;
  std::size_t free = 0;
  std::size_t unknown = 0;

  [[nodiscard]] std::size_t total() const { return occupied + free + unknown; }
  // Fraction of the voxels that some ray has observed.
  [[nodiscard]] double known_fraction() const {
    return total() == 0 ? 0.0 : static_cast<double>(occupied + free) / static_cast<double>(total());
  }
};

struct VoxelMapOptions {
  double resolution = 0.01;  // m, edge of a leaf voxel
  double max_range = 1.5;    // m; farther points only clear the ray up to here
};

class VoxelMap {
 public:
  explicit VoxelMap(VoxelMapOptions options = {});

  // Ray-casts one frame into the map (occupied end points, free space along the rays).
  void insert(const PointCloud& cloud);

  // Marks every voxel whose centre lies in `area` free: for volumes the caller models exactly
  // (a tool rack slot whose tool comes and goes), so stale observations of them do not block.
  void clear(const Aabb& area);
  // The same, leaving the voxels inside any of `keep` as they are: the volume a component left,
  // without the neighbours it touched.
  void clear(const Aabb& area, std::span<const Aabb> keep);
  // Marks every voxel of `area` occupied: a component put where no ray has seen it yet.
  void fill(const Aabb& area);

  [[nodiscard]] VoxelState state(const Vector3& p_W) const;
  // Counts the leaf voxels whose centres lie in `area`.
  [[nodiscard]] VoxelCounts count(const Aabb& area) const;

  // Next-best-view gain: how many distinct unknown voxels of `area` a camera at X_WC would see,
  // casting one ray every pixel_stride pixels through the map and stopping each ray at the first
  // occupied voxel or at max_range (unknown voxels count as transparent: the optimistic bound).
  [[nodiscard]] std::size_t expected_unknown(const Pose& X_WC, const robot::CameraIntrinsics& K,
                                             const Aabb& area, int pixel_stride) const;

  [[nodiscard]] double resolution() const { return options_.resolution; }
  [[nodiscard]] std::size_t frames() const { return frames_; }
  // The tree, shared so that the collision checker (fcl::OcTree) can hold it.
  [[nodiscard]] std::shared_ptr<const octomap::OcTree> octree() const { return tree_; }

 private:
  VoxelMapOptions options_;
  std::shared_ptr<octomap::OcTree> tree_;
  std::size_t frames_ = 0;
};

}  // namespace maintbot::perception
