#include "maintbot/sim/detail/rgbd_renderer.hpp"

#include <numbers>
#include <string>
#include <vector>

namespace maintbot::sim {
namespace {

Pose camera_pose_W(const mjData* d, int camera) {
  Pose X = Pose::Identity();
  X.translation() =
      Vector3(d->cam_xpos[3 * camera], d->cam_xpos[3 * camera + 1], d->cam_xpos[3 * camera + 2]);
  X.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->cam_xmat + 9 * camera);
  // MuJoCo's camera looks along -z with y up; the optical frame along +z with y down.
  X.linear() =
      X.linear() * Eigen::AngleAxisd(std::numbers::pi, Vector3::UnitX()).toRotationMatrix();
  return X;
}

}  // namespace

struct RgbdRenderer::Impl {
  explicit Impl(const robot::CameraIntrinsics& image)
      : egl(image.width, image.height), intrinsics(image) {}
  EglContext egl;
  robot::CameraIntrinsics intrinsics;
  mjvScene scene{};
  mjvCamera camera{};
  mjvOption option{};
  mjrContext render{};
  bool scene_made = false;
  bool render_made = false;
  std::vector<unsigned char> rgb_flipped;
  std::vector<float> depth_flipped;
};

RgbdRenderer::RgbdRenderer(const mjModel* m, const robot::CameraIntrinsics& intrinsics) {
  install_mujoco_handlers();
  impl_ = std::make_unique<Impl>(intrinsics);
  Impl& s = *impl_;
  mjv_defaultScene(&s.scene);
  mjv_defaultCamera(&s.camera);
  mjv_defaultOption(&s.option);
  mjr_defaultContext(&s.render);
  mjv_makeScene(m, &s.scene, 2000);
  s.scene_made = true;
  mjr_makeContext(m, &s.render, mjFONTSCALE_100);
  s.render_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &s.render);
  if (s.render.currentBuffer != mjFB_OFFSCREEN) throw RenderError("no offscreen framebuffer");
  if (s.render.offWidth < intrinsics.width || s.render.offHeight < intrinsics.height) {
    throw RenderError("offscreen buffer smaller than the camera image");
  }
  const auto pixels = static_cast<std::size_t>(intrinsics.width) * intrinsics.height;
  s.rgb_flipped.resize(3 * pixels);
  s.depth_flipped.resize(pixels);
}

RgbdRenderer::~RgbdRenderer() {
  Impl& s = *impl_;
  try {
    s.egl.make_current();
  } catch (const RenderError&) {
    return;  // the context is gone; nothing of MuJoCo's can be freed on it
  }
  if (s.render_made) mjr_freeContext(&s.render);
  if (s.scene_made) mjv_freeScene(&s.scene);
}

robot::RgbdImage RgbdRenderer::render(const mjModel* m, mjData* d, int camera) {
  Impl& s = *impl_;
  s.egl.make_current();
  s.camera.type = mjCAMERA_FIXED;
  s.camera.fixedcamid = camera;
  mjv_updateScene(m, d, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  const mjrRect viewport{0, 0, s.intrinsics.width, s.intrinsics.height};
  mjr_render(viewport, &s.scene, &s.render);
  mjr_readPixels(s.rgb_flipped.data(), s.depth_flipped.data(), viewport, &s.render);

  robot::RgbdImage image;
  image.intrinsics = s.intrinsics;
  image.X_WC = camera_pose_W(d, camera);
  const int w = s.intrinsics.width;
  const int h = s.intrinsics.height;
  image.rgb.resize(static_cast<std::size_t>(3 * w * h));
  image.depth_m.resize(static_cast<std::size_t>(w * h));
  // Perspective depth buffer d in [0, 1]: z = n / (1 - d (1 - n / f)).
  const double extent = m->stat.extent;
  const double znear = m->vis.map.znear * extent;
  const double zfar = m->vis.map.zfar * extent;
  for (int row = 0; row < h; ++row) {
    const int src = h - 1 - row;  // OpenGL rows start at the bottom
    for (int col = 0; col < w; ++col) {
      const auto from = static_cast<std::size_t>(src * w + col);
      const auto to = static_cast<std::size_t>(row * w + col);
      for (int c = 0; c < 3; ++c) image.rgb[3 * to + c] = s.rgb_flipped[3 * from + c];
      const double z_buffer = s.depth_flipped[from];
      image.depth_m[to] = z_buffer >= 1.0
                              ? 0.0F
                              : static_cast<float>(znear / (1.0 - z_buffer * (1.0 - znear / zfar)));
    }
  }
  return image;
}

}  // namespace maintbot::sim
