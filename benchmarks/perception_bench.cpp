// Perception costs: one depth frame into the voxel map, one component's ICP.
#include <benchmark/benchmark.h>

#include <random>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/perception/localization.hpp"
#include "maintbot/perception/voxel_map.hpp"

namespace {

using namespace maintbot;

// A 320 x 240 frame (the scenarios' camera) 0.4 m above a table with an 80 x 50 mm block on it,
// looking straight down: the size and depth range of the cell's frames.
robot::RgbdImage synthetic_frame() {
  robot::RgbdImage image;
  image.intrinsics = {300.0, 300.0, 160.0, 120.0, 320, 240};
  image.X_WC = Pose::Identity();
  image.X_WC.linear() = Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix();
  image.X_WC.translation() = Vector3(0.45, 0.0, 0.4);
  image.depth_m.resize(320 * 240);
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) {
      const bool block = std::abs(u - 160) < 60 && std::abs(v - 120) < 37;
      image.depth_m[static_cast<std::size_t>(v * 320 + u)] = block ? 0.31f : 0.40f;
    }
  }
  perception::add_depth_noise(image, 0.001, 1);
  return image;
}

void BM_VoxelMapUpdatePerFrame(benchmark::State& state) {
  const perception::PointCloud cloud = perception::depth_to_cloud(synthetic_frame());
  for (auto _ : state) {
    perception::VoxelMap map;
    map.insert(cloud);
    benchmark::DoNotOptimize(map.frames());
  }
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_VoxelMapUpdatePerFrame)->Unit(benchmark::kMillisecond);

void BM_IcpValveBlock(benchmark::State& state) {
  const model::Assembly valve =
      model::load_assembly(data_dir() / "scenarios/valve/assembly.yaml");
  const std::size_t c = *valve.find_component("valve");
  const model::Shape& shape = valve.component(c).shape;
  const Pose X_true = valve.X_WC(c);
  // The observed cloud: the faces seen from two oblique cameras, 1 mm noise, 1.2 mm spacing (the
  // pixel footprint at 0.35 m).
  const std::vector<Vector3> origins{X_true * Vector3(-0.10, -0.12, 0.30),
                                     X_true * Vector3(-0.10, 0.12, 0.30)};
  const perception::SurfaceSamples surface = perception::sample_surface(shape, 0.0012);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<Vector3> points;
  std::vector<Vector3> normals;
  for (std::size_t i = 0; i < surface.points_C.size(); ++i) {
    const Vector3 p = X_true * surface.points_C[i];
    const Vector3 n = X_true.linear() * surface.normals_C[i];
    if (n.dot(origins[0] - p) <= 0.0 && n.dot(origins[1] - p) <= 0.0) continue;
    points.push_back(p + noise(rng) * n);
    normals.push_back(n);
  }
  Pose X_prior = X_true;
  X_prior.translation() += Vector3(0.003, -0.003, 0.002);
  X_prior.linear() =
      Eigen::AngleAxisd(0.035, Vector3::UnitZ()).toRotationMatrix() * X_prior.linear();
  const perception::Localizer localizer;
  const perception::SurfaceSamples samples = localizer.samples_for(shape);
  double error = 0.0;
  for (auto _ : state) {
    const perception::ShapeFit fit =
        localizer.register_shape(samples, X_prior, points, normals, origins);
    error = translation_distance(fit.X_WC, X_true);
    benchmark::DoNotOptimize(error);
  }
  state.counters["observed"] = static_cast<double>(points.size());
  state.counters["error_mm"] = 1e3 * error;
}
BENCHMARK(BM_IcpValveBlock)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
