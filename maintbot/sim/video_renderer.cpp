#include "maintbot/sim/video_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/egl_context.hpp"
#include "maintbot/sim/detail/mujoco_support.hpp"

namespace maintbot::sim {
namespace {

// MuJoCo's scene and render context on the current EGL context, freed with it.
struct MjRender {
  mjvScene scene{};
  mjrContext context{};
  explicit MjRender(const mjModel* m) {
    mjv_defaultScene(&scene);
    mjr_defaultContext(&context);
    mjv_makeScene(m, &scene, 4000);
    mjr_makeContext(m, &context, mjFONTSCALE_150);
  }
  ~MjRender() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }
  MjRender(const MjRender&) = delete;
  MjRender& operator=(const MjRender&) = delete;
};

// A free camera on the work piece (the components as they stood at the start), from the front
// right and above, far enough to see the arm reach in.
mjvCamera work_piece_camera(const Recording& r) {
  Vector3 lo = Vector3::Constant(1e9);
  Vector3 hi = Vector3::Constant(-1e9);
  for (std::size_t b = 0; b < r.bodies.size(); ++b) {
    if (r.bodies[b].kind != BodyKind::kComponent) continue;
    const BodyPose& p = r.pose(0, b);
    const Vector3 x(p[0], p[1], p[2]);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (lo.x() > hi.x()) lo = hi = Vector3(0.4, 0.0, 0.1);
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  const Vector3 centre = 0.5 * (lo + hi);
  for (int k = 0; k < 3; ++k) camera.lookat[k] = centre[k];
  camera.lookat[2] += 0.1;
  camera.distance = std::max(1.3, 2.5 * (hi - lo).norm());
  camera.azimuth = 150.0;
  camera.elevation = -28.0;
  return camera;
}

}  // namespace

int render_video(const Recording& recording, const VideoOptions& options,
                 const std::function<std::string(double t)>& caption, FrameSink& sink) {
  if (!recording.cell || recording.frames() == 0 || recording.qpos.empty()) {
    throw ScenarioError("video: the trial was not recorded (no cell or no frames)");
  }
  install_mujoco_handlers();
  ModelPtr model = compile_mjcf(*recording.cell, "video/cell.xml");
  mjModel* m = model.get();
  if (static_cast<std::size_t>(m->nq) != recording.qpos.front().size()) {
    throw ScenarioError("video: the recording's state does not fit its cell");
  }
  m->vis.global.offwidth = options.width;
  m->vis.global.offheight = options.height;
  m->vis.quality.offsamples = 4;  // the cell renders its depth camera single-sampled; videos smooth
  const DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const EglContext egl(options.width, options.height);
  MjRender render(m);
  mjr_setBuffer(mjFB_OFFSCREEN, &render.context);
  if (render.context.offWidth < options.width || render.context.offHeight < options.height) {
    throw RenderError("offscreen buffer smaller than the video frame");
  }
  mjvOption option;
  mjv_defaultOption(&option);
  mjvCamera camera = work_piece_camera(recording);
  const mjrRect viewport{0, 0, options.width, options.height};
  const auto w = static_cast<std::size_t>(options.width);
  const auto h = static_cast<std::size_t>(options.height);
  std::vector<std::uint8_t> flipped(3 * w * h);
  std::vector<std::uint8_t> rgb(3 * w * h);
  const double t0 = recording.t.front();
  const double t1 = recording.t.back();
  const double step = options.speed / options.fps;
  int frames = 0;
  std::size_t f = 0;
  for (double t = t0; t <= t1 + 1e-9; t = t0 + step * ++frames) {
    while (f + 1 < recording.frames() && recording.t[f + 1] <= t + 1e-9) ++f;
    std::copy(recording.qpos[f].begin(), recording.qpos[f].end(), d->qpos);
    mj_fwdPosition(m, d);
    mjv_updateScene(m, d, &option, nullptr, &camera, mjCAT_ALL, &render.scene);
    mjr_render(viewport, &render.scene, &render.context);
    const std::string text = caption ? caption(t) : std::string();
    if (!text.empty()) {
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text.c_str(), nullptr, &render.context);
    }
    mjr_readPixels(flipped.data(), nullptr, viewport, &render.context);
    for (std::size_t row = 0; row < h; ++row) {  // OpenGL rows start at the bottom
      std::copy_n(flipped.begin() + static_cast<long>(3 * w * (h - 1 - row)), 3 * w,
                  rgb.begin() + static_cast<long>(3 * w * row));
    }
    sink.write(rgb, options.width, options.height);
  }
  return frames;
}

}  // namespace maintbot::sim
