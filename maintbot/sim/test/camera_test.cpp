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

// Headless RGB-D: every pixel's depth is that of the surface its centre's ray meets, as MuJoCo's
// own ray cast (mj_ray, the geoms the renderer draws) finds it. With the offscreen buffer's
// default 4x multisampling the depth resolve kept one sample, (-1/8, -3/8) px off the centre: the
// rms over the surfaces was 0.048 mm and 0.84 % of the pixels (silhouettes) disagreed by more
// than 2 mm, which put the valve's manifold 0.3-0.4 mm off along its length in every survey.
// Single-sampled, 0.007 mm and 0.19 %; with cylinders drawn in 128 slices instead of 28 (whose
// flats lay 0.75 mm inside the cooling lubricant's 0.12 m tank), 0.0006-0.003 mm and 0.0-0.19 %.
TEST(RgbdRendering, EveryPixelsDepthIsWhereItsCentresRayMeetsTheScene) {
  for (const char* name : {"valve", "panel", "peg_in_hole"}) {
    SimulatedRobot robot(test::scenario_cell(name));
    const std::optional<robot::RgbdImage> image = robot.capture_rgbd();
    if (!image) GTEST_SKIP() << "EGL could not create a surfaceless OpenGL context on this machine";
    const robot::CameraIntrinsics& K = image->intrinsics;
    ASSERT_EQ(image->depth_m.size(), static_cast<std::size_t>(K.width * K.height));
    const mjModel* m = MujocoAccess::model(robot);
    mjData* d = MujocoAccess::data(robot);
    const int camera_body = m->geom_bodyid[mj_name2id(m, mjOBJ_GEOM, "camera_geom")];
    mjtByte drawn[mjNGROUP] = {1, 1, 1, 0, 0, 0};  // mjv_defaultOption's visible groups
    const Vector3 o_W = image->X_WC.translation();
    int surface = 0;
    int apart = 0;
    double sum_squares = 0.0;
    for (int v = 0; v < K.height; ++v) {
      for (int u = 0; u < K.width; ++u) {
        const double depth = image->depth_m[static_cast<std::size_t>(v * K.width + u)];
        // The ray's direction has unit z in the camera frame: mj_ray's distance is the z-depth.
        const Vector3 ray_C((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1.0);
        const Vector3 ray_W = image->X_WC.linear() * ray_C;
        int geom = -1;
        const double z = mj_ray(m, d, o_W.data(), ray_W.data(), drawn, 1, camera_body, &geom);
        ASSERT_GT(z, 0.0) << name << ": the cell is closed by the table";
        ASSERT_GT(depth, 0.0) << name << " pixel " << u << ", " << v;
        if (std::abs(depth - z) > 2e-3) {
          ++apart;
        } else {
          ++surface;
          sum_squares += (depth - z) * (depth - z);
        }
      }
    }
    const double rms_mm = 1e3 * std::sqrt(sum_squares / surface);
    const double apart_share = static_cast<double>(apart) / (K.width * K.height);
    EXPECT_LT(rms_mm, 0.02) << name;
    EXPECT_LT(apart_share, 0.004) << name;
    RecordProperty(std::string(name) + "_depth_rms_mm", std::to_string(rms_mm));
    RecordProperty(std::string(name) + "_pixels_apart", std::to_string(apart));
    long sum = 0;  // colour is rendered too (not all black)
    for (const std::uint8_t c : image->rgb) sum += c;
    EXPECT_GT(sum, 0) << name;
  }
}

}  // namespace
}  // namespace maintbot::sim
