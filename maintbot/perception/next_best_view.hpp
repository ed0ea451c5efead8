// Next-best-view over a candidate set of camera poses: the next view is the one whose frustum
// would observe the most unknown voxels of the work area (VoxelMap::expected_unknown), repeated
// until the known fraction of the work area reaches a goal. The fixed sweep visits the candidates
// in their given order instead; it is the baseline NBV is measured against.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "maintbot/perception/voxel_map.hpp"

namespace maintbot::perception {

enum class ViewStrategy { kNextBestView, kFixedSweep };

struct ViewPlanOptions {
  ViewStrategy strategy = ViewStrategy::kNextBestView;
  double coverage_goal = 0.9;  // known fraction of the work area's voxels
  std::size_t max_views = 20;
  int gain_pixel_stride = 8;  // one gain ray every this many pixels
};

struct ViewChoice {
  std::size_t candidate = 0;
  std::size_t expected_unknown = 0;  // voxels
};

struct ViewPlanResult {
  std::vector<std::size_t> views;  // candidate indices in the order taken
  std::vector<double> coverage;    // known fraction after each view
  bool covered = false;            // the goal was reached
};

// A frame taken from candidate i (the robot moves there and captures); nullopt if the view
// could not be taken (unreachable, no renderer), which skips the candidate.
using CaptureView = std::function<std::optional<PointCloud>(std::size_t candidate)>;

// The untaken candidate with the largest expected gain; nullopt when none is left or none would
// see any unknown voxel.
[[nodiscard]] std::optional<ViewChoice> next_best_view(const VoxelMap& map,
                                                       std::span<const Pose> candidates_X_WC,
                                                       const std::vector<bool>& taken,
                                                       const robot::CameraIntrinsics& K,
                                                       const Aabb& area, int pixel_stride);

// Takes views into `map` until the work area is covered or the options' view budget is spent.
[[nodiscard]] ViewPlanResult cover_work_area(VoxelMap& map, std::span<const Pose> candidates_X_WC,
                                             const robot::CameraIntrinsics& K, const Aabb& area,
                                             const CaptureView& capture,
                                             const ViewPlanOptions& options = {});

}  // namespace maintbot::perception
