// A headless OpenGL context for MuJoCo's renderer: Mesa's surfaceless EGL platform and a pbuffer,
// no display needed. The one place that sets EGL up (the wrist camera's RGB-D renderer and the
// video renderer both use it). Sim-private.
#pragma once

#include <stdexcept>

namespace maintbot::sim {

// No EGL display, config or context could be created.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EglContext {
 public:
  // A desktop-OpenGL context with RGBA8 and a 24-bit depth buffer on a width × height pbuffer,
  // made current on the calling thread; throws RenderError.
  EglContext(int width, int height);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on the calling thread; throws RenderError.
  void make_current() const;

 private:
  void* display_;
  void* surface_;
  void* context_;
};

}  // namespace maintbot::sim
