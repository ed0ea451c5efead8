#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

// Point features are the pinhole projection of the markers' true positions: with no noise every
// visible marker sits at K * p_C / z to round-off, and from the home pose all four markers of
// the valve are seen. Frames arrive at the scenario's 20 Hz.
TEST(WristCamera, ProjectsVisibleMarkersAtTwentyHertz) {
  SimulatedRobot robot(test::scenario_cell("valve"));
  robot.run_for(1.0);
  robot::CameraFrame frame;
  ASSERT_TRUE(robot.read_camera(frame));
  EXPECT_EQ(frame.sequence, 20u);
  const robot::CameraIntrinsics& K = robot.camera_intrinsics();
  const Pose X_CW = frame.X_WC.inverse();
  EXPECT_LT(translation_distance(frame.X_WC, robot.camera_pose()), 1e-3);
  int valve_markers = 0;
  for (const robot::ImagePoint& point : frame.points) {
    const Vector3 p_C = X_CW * (robot.truth().component_pose(point.component) *
                                robot.layout().components[point.component].markers_C[point.marker]);
    EXPECT_NEAR(point.uv.x(), K.fx * p_C.x() / p_C.z() + K.cx, 1e-6);
    EXPECT_NEAR(point.uv.y(), K.fy * p_C.y() / p_C.z() + K.cy, 1e-6);
    EXPECT_NEAR(point.depth_m, p_C.z(), 1e-9);
    if (robot.component_names()[point.component] == "valve") ++valve_markers;
  }
  EXPECT_EQ(valve_markers, 4);
}

// Occlusion: with the gripper closed right above the valve, the fingers and housing hide markers
// the unobstructed view shows. Pixel noise and frame drops follow their settings.
TEST(WristCamera, HidesOccludedMarkersAndInjectsNoiseAndDrops) {
  const model::Assembly assembly = test::scenario("valve");
  SimConfig config;
  config.initial_tool = "gripper";
  config.faults.camera.drop_probability = 0.5;
  config.faults.camera.pixel_noise_px = 1.0;
  config.seed = 9;
  SimulatedRobot robot(build_cell(assembly, default_arm_mjcf_path()), config);
  const int valve = robot.truth().component_index("valve");
  robot.run_for(10.0);  // 200 camera periods
  robot::CameraFrame frame;
  ASSERT_TRUE(robot.read_camera(frame));
  EXPECT_NEAR(static_cast<double>(frame.sequence), 100.0, 25.0);  // binomial(200, 0.5): 3.5 sigma
  // The mounted gripper hangs 0.13 m below the flange, in the camera's view of the valve.
  const Pose X_WV = robot.truth().component_pose(valve);
  ASSERT_LT(test::move_tcp(robot, test::downward_at(X_WV * Vector3(0.0, 0.0, 0.08)), 3.0), 1e-3);
  robot.run_for(0.2);
  ASSERT_TRUE(robot.read_camera(frame));
  int seen = 0;
  for (const robot::ImagePoint& point : frame.points) seen += point.component == valve ? 1 : 0;
  EXPECT_LT(seen, 4);
}

// Headless RGB-D: the depth image puts a known surface at its true distance. The manifold's top
// (z = 0.04 m, beside the valve) seen from the home pose must be within 2 mm of the ray's true
// z-depth in the camera frame (issue 6).
TEST(RgbdRendering, DepthImagePutsAKnownSurfaceAtItsTrueDistance) {
  SimulatedRobot robot(test::scenario_cell("valve"));
  const std::optional<robot::RgbdImage> image = robot.capture_rgbd();
  if (!image) GTEST_SKIP() << "EGL could not create a surfaceless OpenGL context on this machine";
  const robot::CameraIntrinsics& K = image->intrinsics;
  ASSERT_EQ(image->depth_m.size(), static_cast<std::size_t>(K.width * K.height));
  const Vector3 p_W(0.45, 0.06, 0.04);  // on the manifold's top face, clear of the valve
  const Vector3 p_C = image->X_WC.inverse() * p_W;
  const int u = static_cast<int>(std::lround(K.fx * p_C.x() / p_C.z() + K.cx));
  const int v = static_cast<int>(std::lround(K.fy * p_C.y() / p_C.z() + K.cy));
  ASSERT_TRUE(u >= 0 && v >= 0 && u < K.width && v < K.height);
  // The pixel centre's ray hits the plane z = 0.04 at a slightly different point: intersect it.
  const Vector3 ray_C((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
  const Vector3 ray_W = image->X_WC.linear() * ray_C;
  const double s = (0.04 - image->X_WC.translation().z()) / ray_W.z();
  const double expected_depth = s;  // ray_C has unit z
  const double depth = image->depth_m[static_cast<std::size_t>(v * K.width + u)];
  EXPECT_NEAR(depth, expected_depth, 0.002);
  RecordProperty("depth_error_mm", std::to_string(1e3 * (depth - expected_depth)));
  // Colour is rendered too (not all black).
  long sum = 0;
  for (const std::uint8_t c : image->rgb) sum += c;
  EXPECT_GT(sum, 0);
}

}  // namespace
}  // namespace maintbot::sim
