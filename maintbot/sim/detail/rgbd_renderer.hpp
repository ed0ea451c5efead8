// Headless RGB-D rendering of the wrist camera through MuJoCo's OpenGL renderer on an EGL
// surfaceless context (Mesa's EGL_PLATFORM_SURFACELESS_MESA and a pbuffer: no display needed).
// About 35 ms for 640x480 on the CPU renderer here, so render small images, rarely.
#pragma once

#include <memory>

#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/sim/egl_context.hpp"
#include "maintbot/sim/detail/mujoco_support.hpp"

namespace maintbot::sim {

class RgbdRenderer {
 public:
  // Creates the EGL context and MuJoCo's render context for `m`; throws RenderError.
  RgbdRenderer(const mjModel* m, const robot::CameraIntrinsics& intrinsics);
  ~RgbdRenderer();
  RgbdRenderer(const RgbdRenderer&) = delete;
  RgbdRenderer& operator=(const RgbdRenderer&) = delete;

  // Renders fixed camera `camera` of the current state. Depth is metric z along the optical axis,
  // linearised from the z-buffer with the model's znear and zfar; 0 where the far plane is hit.
  [[nodiscard]] robot::RgbdImage render(const mjModel* m, mjData* d, int camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maintbot::sim
