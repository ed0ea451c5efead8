#include "maintbot/sim/rgbd_renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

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
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  robot::CameraIntrinsics intrinsics;
  mjvScene scene{};
  mjvCamera camera{};
  mjvOption option{};
  mjrContext render{};
  bool scene_made = false;
  bool render_made = false;
  std::vector<unsigned char> rgb_flipped;
  std::vector<float> depth_flipped;

  void make_current() const {
    if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) {
      throw RenderError("eglMakeCurrent failed");
    }
  }
};

RgbdRenderer::RgbdRenderer(const mjModel* m, const robot::CameraIntrinsics& intrinsics)
    : impl_(std::make_unique<Impl>()) {
  install_mujoco_handlers();
  Impl& s = *impl_;
  s.intrinsics = intrinsics;
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr) {
    s.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (s.display == EGL_NO_DISPLAY) s.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0;
  EGLint minor = 0;
  if (s.display == EGL_NO_DISPLAY || eglInitialize(s.display, &major, &minor) != EGL_TRUE) {
    throw RenderError("no EGL display (surfaceless Mesa platform)");
  }
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(s.display, config_attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    throw RenderError("no EGL config with RGBA8, depth 24 and desktop OpenGL");
  }
  const EGLint pbuffer_attributes[] = {EGL_WIDTH, intrinsics.width, EGL_HEIGHT, intrinsics.height,
                                       EGL_NONE};
  s.surface = eglCreatePbufferSurface(s.display, config, pbuffer_attributes);
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw RenderError("EGL cannot bind desktop OpenGL");
  s.context = eglCreateContext(s.display, config, EGL_NO_CONTEXT, nullptr);
  if (s.context == EGL_NO_CONTEXT) throw RenderError("EGL context creation failed");
  s.make_current();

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
  if (s.display != EGL_NO_DISPLAY && s.context != EGL_NO_CONTEXT) {
    eglMakeCurrent(s.display, s.surface, s.surface, s.context);
  }
  if (s.render_made) mjr_freeContext(&s.render);
  if (s.scene_made) mjv_freeScene(&s.scene);
  if (s.display != EGL_NO_DISPLAY) {
    eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (s.context != EGL_NO_CONTEXT) eglDestroyContext(s.display, s.context);
    if (s.surface != EGL_NO_SURFACE) eglDestroySurface(s.display, s.surface);
    // Not eglTerminate: the surfaceless display is one per process, shared by every renderer
    // (a campaign's workers each have one); terminating it under another thread's renderer
    // crashed libEGL_mesa (segfault in a refcount) and failed that thread's eglChooseConfig.
    eglReleaseThread();
  }
}

robot::RgbdImage RgbdRenderer::render(const mjModel* m, mjData* d, int camera) {
  Impl& s = *impl_;
  s.make_current();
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
