// The voxel map from rendered views and next-best-view against a fixed sweep.
#include "maintbot/perception/voxel_map.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "maintbot/perception/next_best_view.hpp"
#include "maintbot/perception/test/perception_test_support.hpp"

namespace maintbot::perception {
namespace {

// The valve assembly and the air above it up to 0.12 m (x, y centred on X_WA = (0.45, 0)).
const Aabb kWorkArea{Vector3(0.31, -0.13, 0.005), Vector3(0.59, 0.13, 0.12)};

// Nine camera poses 0.4 m above a 3 x 3 grid over the work area, each looking down and half-way
// towards the work area's centre, in raster order (the fixed sweep's order).
std::vector<Pose> candidate_views() {
  std::vector<Pose> views;
  const Vector3 centre(0.45, 0.0, 0.05);
  for (const double x : {0.33, 0.45, 0.57}) {
    for (const double y : {-0.14, 0.0, 0.14}) {
      const Vector3 eye(x, y, 0.40);
      const Vector3 below(x, y, 0.05);
      views.push_back(test::look_at(eye, 0.5 * (below + centre)));
    }
  }
  return views;
}

struct CoverageRun {
  ViewPlanResult result;
  VoxelCounts counts;
};

CoverageRun run(ViewStrategy strategy, double goal) {
  const model::Assembly valve = test::scenario("valve");
  test::SceneCamera camera(valve);
  const std::vector<Pose> views = candidate_views();
  VoxelMap map;
  DepthToCloudOptions cloud_options;
  cloud_options.stride = 2;
  std::uint64_t seed = 5;
  const CaptureView capture = [&](std::size_t i) -> std::optional<PointCloud> {
    if (!camera.move_camera(views[i])) return std::nullopt;
    auto image = camera.capture(0.001, seed++);
    if (!image) return std::nullopt;
    return depth_to_cloud(*image, cloud_options);
  };
  ViewPlanOptions options;
  options.strategy = strategy;
  options.coverage_goal = goal;
  options.max_views = views.size();
  CoverageRun out;
  out.result =
      cover_work_area(map, views, camera.robot().camera_intrinsics(), kWorkArea, capture, options);
  out.counts = map.count(kWorkArea);
  return out;
}

TEST(VoxelMap, RenderedViewMarksSurfacesOccupiedAndRaysFree) {
  const model::Assembly valve = test::scenario("valve");
  test::SceneCamera camera(valve);
  ASSERT_TRUE(
      camera.move_camera(test::look_at(Vector3(0.40, -0.05, 0.40), Vector3(0.45, 0, 0.05))));
  const auto image = camera.capture(0.001, 3);
  ASSERT_TRUE(image.has_value());
  VoxelMap map;
  map.insert(depth_to_cloud(*image));
  // The valve block's top face (z = 0.09) is occupied, the air 3 cm above it free, and the
  // inside of the block, behind its surface, was never observed.
  EXPECT_EQ(map.state(Vector3(0.45, 0.0, 0.0895)), VoxelState::kOccupied);
  EXPECT_EQ(map.state(Vector3(0.42, 0.0, 0.12)), VoxelState::kFree);
  EXPECT_EQ(map.state(Vector3(0.45, 0.0, 0.065)), VoxelState::kUnknown);
  const VoxelCounts counts = map.count(kWorkArea);
  EXPECT_GT(counts.occupied, 0u);
  EXPECT_GT(counts.free, counts.occupied);
  EXPECT_GT(counts.unknown, 0u);
}

// Views needed to reach `goal`, from a coverage curve; SIZE_MAX if never reached.
std::size_t views_to_reach(const std::vector<double>& coverage, double goal) {
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    if (coverage[i] >= goal) return i + 1;
  }
  return SIZE_MAX;
}

TEST(NextBestView, CoversTheWorkAreaInFewerViewsThanAFixedSweep) {
  // Every reachable candidate is taken (goal 1 is never met: the solids inside the work area,
  // about 6 % of it, are never observed), and the two coverage curves are compared at goals up
  // to 84 %; the reachable views saturate near 85 %.
  const CoverageRun nbv = run(ViewStrategy::kNextBestView, 1.0);
  const CoverageRun sweep = run(ViewStrategy::kFixedSweep, 1.0);
  auto print = [](const char* name, const CoverageRun& r) {
    std::printf("%s: %zu views, coverage", name, r.result.views.size());
    for (const double c : r.result.coverage) std::printf(" %.3f", c);
    std::printf("\n");
  };
  print("next-best-view", nbv);
  print("fixed sweep", sweep);
  std::size_t nbv_total = 0;
  std::size_t sweep_total = 0;
  for (const double goal : {0.75, 0.80, 0.84}) {
    const std::size_t a = views_to_reach(nbv.result.coverage, goal);
    const std::size_t b = views_to_reach(sweep.result.coverage, goal);
    std::printf("goal %.2f: next-best-view %zu views, fixed sweep %zu views\n", goal, a, b);
    ASSERT_NE(a, SIZE_MAX);
    EXPECT_LE(a, b);
    nbv_total += a;
    sweep_total += std::min(b, sweep.result.coverage.size() + 1);
  }
  EXPECT_LT(nbv_total, sweep_total);
  // Coverage never drops as views are added (a voxel once observed stays known).
  for (std::size_t i = 1; i < nbv.result.coverage.size(); ++i) {
    EXPECT_GE(nbv.result.coverage[i], nbv.result.coverage[i - 1]);
  }
}

}  // namespace
}  // namespace maintbot::perception
