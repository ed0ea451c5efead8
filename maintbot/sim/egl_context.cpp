#include "maintbot/sim/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace maintbot::sim {

EglContext::EglContext(int width, int height)
    : display_(EGL_NO_DISPLAY), surface_(EGL_NO_SURFACE), context_(EGL_NO_CONTEXT) {
  EGLDisplay display = EGL_NO_DISPLAY;
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr) {
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0;
  EGLint minor = 0;
  if (display == EGL_NO_DISPLAY || eglInitialize(display, &major, &minor) != EGL_TRUE) {
    throw RenderError("no EGL display (surfaceless Mesa platform)");
  }
  display_ = display;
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
  if (eglChooseConfig(display, config_attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    throw RenderError("no EGL config with RGBA8, depth 24 and desktop OpenGL");
  }
  const EGLint pbuffer_attributes[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
  surface_ = eglCreatePbufferSurface(display, config, pbuffer_attributes);
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw RenderError("EGL cannot bind desktop OpenGL");
  context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context_ == EGL_NO_CONTEXT) throw RenderError("EGL context creation failed");
  make_current();
}

EglContext::~EglContext() {
  if (display_ == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
  // Not eglTerminate: the surfaceless display is one per process, shared by every renderer (a
  // campaign's workers each have one); terminating it under another thread's renderer crashed
  // libEGL_mesa (segfault in a refcount) and failed that thread's eglChooseConfig.
  eglReleaseThread();
}

void EglContext::make_current() const {
  if (eglMakeCurrent(display_, surface_, surface_, context_) != EGL_TRUE) {
    throw RenderError("eglMakeCurrent failed");
  }
}

}  // namespace maintbot::sim
