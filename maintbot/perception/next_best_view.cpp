#include "maintbot/perception/next_best_view.hpp"

namespace maintbot::perception {

std::optional<ViewChoice> next_best_view(const VoxelMap& map, std::span<const Pose> candidates_X_WC,
                                         const std::vector<bool>& taken,
                                         const robot::CameraIntrinsics& K, const Aabb& area,
                                         int pixel_stride) {
  std::optional<ViewChoice> best;
  for (std::size_t i = 0; i < candidates_X_WC.size(); ++i) {
    if (i < taken.size() && taken[i]) continue;
    const std::size_t gain = map.expected_unknown(candidates_X_WC[i], K, area, pixel_stride);
    if (gain > 0 && (!best || gain > best->expected_unknown)) best = ViewChoice{i, gain};
  }
  return best;
}

ViewPlanResult cover_work_area(VoxelMap& map, std::span<const Pose> candidates_X_WC,
                               const robot::CameraIntrinsics& K, const Aabb& area,
                               const CaptureView& capture, const ViewPlanOptions& options) {
  ViewPlanResult result;
  std::vector<bool> taken(candidates_X_WC.size(), false);
  std::size_t sweep_next = 0;
  double coverage = map.count(area).known_fraction();
  while (coverage < options.coverage_goal && result.views.size() < options.max_views) {
    std::optional<std::size_t> pick;
    if (options.strategy == ViewStrategy::kNextBestView) {
      if (const auto choice =
              next_best_view(map, candidates_X_WC, taken, K, area, options.gain_pixel_stride)) {
        pick = choice->candidate;
      }
    } else if (sweep_next < candidates_X_WC.size()) {
      pick = sweep_next++;
    }
    if (!pick) break;
    taken[*pick] = true;
    const std::optional<PointCloud> cloud = capture(*pick);
    if (!cloud) continue;
    map.insert(*cloud);
    coverage = map.count(area).known_fraction();
    result.views.push_back(*pick);
    result.coverage.push_back(coverage);
  }
  result.covered = coverage >= options.coverage_goal;
  return result;
}

}  // namespace maintbot::perception
