// Headless OpenGL through EGL: Mesa's surfaceless platform (llvmpipe without a GPU), falling
// back to an EGL device, then the default display. Renders into an RGBA8 framebuffer object.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "c_api_internal.h"
#include "gl.h"

struct limner_headless {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint fbo = 0, colour = 0;
  int width = 0, height = 0;
  std::string description;
};

namespace {

// hardware_only: skip Mesa's software device (llvmpipe), which Mesa lists among the devices.
EGLDisplay open_device_display(PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display, bool hardware_only = false) {
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!get_platform_display || !query_devices) return EGL_NO_DISPLAY;
  EGLDeviceEXT devices[8];
  EGLint count = 0;
  if (query_devices(8, devices, &count))
    for (EGLint i = 0; i < count; ++i) {
      const char* ext = query_string ? query_string(devices[i], EGL_EXTENSIONS) : nullptr;
      if (hardware_only && ext && std::string(ext).find("EGL_MESA_device_software") != std::string::npos) continue;
      EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
    }
  return EGL_NO_DISPLAY;
}

// LIMNER_EGL_PLATFORM=device tries the hardware EGL devices (a GPU) before Mesa's surfaceless platform.
EGLDisplay open_display() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const std::string extensions = client ? client : "";
  const char* platform = std::getenv("LIMNER_EGL_PLATFORM");
  if (platform && std::string(platform) == "device")
    if (EGLDisplay d = open_device_display(get_platform_display, true); d != EGL_NO_DISPLAY) return d;
  if (get_platform_display && extensions.find("EGL_MESA_platform_surfaceless") != std::string::npos) {
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  }
  if (EGLDisplay d = open_device_display(get_platform_display); d != EGL_NO_DISPLAY) return d;
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  return EGL_NO_DISPLAY;
}

limner_status make_framebuffer(limner_headless* h, int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    return limner::capi::fail(LIMNER_ERROR_INVALID_ARGUMENT, "headless size must be 1..16384 pixels per side");
  if (!h->fbo) glGenFramebuffers(1, &h->fbo);
  if (!h->colour) glGenRenderbuffers(1, &h->colour);
  glBindRenderbuffer(GL_RENDERBUFFER, h->colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, h->fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, h->colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return limner::capi::fail(LIMNER_ERROR_GL, "headless framebuffer is incomplete");
  h->width = width;
  h->height = height;
  glViewport(0, 0, width, height);
  return LIMNER_OK;
}

}  // namespace

extern "C" limner_status limner_headless_create(int width, int height, limner_headless** out) {
  using limner::capi::fail;
  if (!out) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_headless_create: out is NULL");
  *out = nullptr;
  auto* h = new (std::nothrow) limner_headless();
  if (!h) return fail(LIMNER_ERROR_OUT_OF_MEMORY, "out of memory");
  h->display = open_display();
  if (h->display == EGL_NO_DISPLAY) {
    delete h;
    return fail(LIMNER_ERROR_GL, "no EGL display (tried Mesa surfaceless, EGL devices and the default display)");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    limner_headless_destroy(h);
    return fail(LIMNER_ERROR_GL, "EGL cannot bind the desktop OpenGL API");
  }
  const EGLint attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  // Configless contexts (EGL_KHR_no_config_context) suit surfaceless rendering into an FBO.
  h->context = eglCreateContext(h->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (h->context == EGL_NO_CONTEXT) {
    EGLConfig config;
    EGLint n = 0;
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                        EGL_NONE};
    if (eglChooseConfig(h->display, config_attributes, &config, 1, &n) && n > 0)
      h->context = eglCreateContext(h->display, config, EGL_NO_CONTEXT, attributes);
  }
  if (h->context == EGL_NO_CONTEXT) {
    limner_headless_destroy(h);
    return fail(LIMNER_ERROR_GL, "EGL cannot create an OpenGL 3.3 core context");
  }
  if (!eglMakeCurrent(h->display, EGL_NO_SURFACE, EGL_NO_SURFACE, h->context)) {
    limner_headless_destroy(h);
    return fail(LIMNER_ERROR_GL, "EGL cannot make the context current without a surface");
  }
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  h->description = std::string("OpenGL ") + (version ? version : "?") + " | " + (renderer ? renderer : "?");
  if (limner_status st = make_framebuffer(h, width, height); st != LIMNER_OK) {
    limner_headless_destroy(h);
    return st;
  }
  *out = h;
  return LIMNER_OK;
}

extern "C" limner_status limner_headless_resize(limner_headless* h, int width, int height) {
  if (!h) return limner::capi::fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_headless_resize: NULL handle");
  if (width == h->width && height == h->height) {
    glBindFramebuffer(GL_FRAMEBUFFER, h->fbo);
    return LIMNER_OK;
  }
  return make_framebuffer(h, width, height);
}

extern "C" limner_status limner_headless_read_rgba(limner_headless* h, uint8_t* out) {
  if (!h || !out) return limner::capi::fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_headless_read_rgba: NULL argument");
  glBindFramebuffer(GL_READ_FRAMEBUFFER, h->fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const size_t row = size_t(h->width) * 4;
  std::vector<uint8_t> bottom_up(row * size_t(h->height));
  glReadPixels(0, 0, h->width, h->height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  if (glGetError() != GL_NO_ERROR) return limner::capi::fail(LIMNER_ERROR_GL, "glReadPixels failed");
  for (int y = 0; y < h->height; ++y)
    std::copy_n(bottom_up.data() + row * size_t(h->height - 1 - y), row, out + row * size_t(y));
  return LIMNER_OK;
}

extern "C" const char* limner_headless_description(const limner_headless* h) { return h ? h->description.c_str() : ""; }

extern "C" void limner_headless_destroy(limner_headless* h) {
  if (!h) return;
  if (h->context != EGL_NO_CONTEXT) {
    eglMakeCurrent(h->display, EGL_NO_SURFACE, EGL_NO_SURFACE, h->context);
    if (h->fbo) glDeleteFramebuffers(1, &h->fbo);
    if (h->colour) glDeleteRenderbuffers(1, &h->colour);
    eglMakeCurrent(h->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(h->display, h->context);
  }
  // The display stays initialised: Mesa shares it per process and other contexts may use it.
  delete h;
}
