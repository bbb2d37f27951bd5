// The smallest host application embedding the Limner runtime, turning slowly around the volume:
// in a GLFW window whose OpenGL 3.3 core context the renderer draws into, or headless on the
// library's EGL context, printing what the last frame shows (and writing it as PNG with --out).
// With --view it opens the pack at one of its named views (a lesson saved with `limner-play
// views` or the viewer) and keeps it still.
//   limner_embed_sample PACK [--view NAME] [--frames N] [--headless [--out FRAME.png]]
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "limner/limner.hpp"

#if LIMNER_EMBED_HAVE_GLFW
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#endif

namespace {

struct Options {
  const char* pack = nullptr;
  int frames = 0;  // 0: until the window closes
  bool headless = false;
  const char* out = nullptr;
  const char* view = nullptr;  // a named view of the pack; null: turn around the volume
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc)
      o.frames = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--headless") == 0)
      o.headless = true;
    else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc)
      o.out = argv[++i];
    else if (std::strcmp(argv[i], "--view") == 0 && i + 1 < argc)
      o.view = argv[++i];
    else if (argv[i][0] != '-' && !o.pack)
      o.pack = argv[i];
    else
      return false;
  }
  return o.pack != nullptr && o.frames >= 0;
}

// Pack and renderer on the current context, at the named view if any; null (with the reason
// printed) if either fails or the pack has no such view.
limner::RendererHandle open_renderer(const char* path, const char* view) {
  limner::PackHandle pack = limner::open_pack(path);
  limner::RendererHandle renderer = pack ? limner::make_renderer(pack) : limner::RendererHandle();
  if (renderer && view && limner_apply_view(renderer.get(), pack.get(), view, nullptr) != LIMNER_OK) renderer.reset();
  if (!renderer) std::fprintf(stderr, "%s: %s\n", path, limner::last_error().c_str());
  return renderer;  // the renderer keeps what it needs; the pack closes here
}

// Turns slowly around the volume, unless a view holds the camera.
void turn(const Options& o, limner_renderer* renderer, float degrees) {
  if (!o.view) limner_set_orbit(renderer, -60.0f + degrees, 25.0f, 1.0f);
}

int run_headless(const Options& o) {
  const int w = 256, h = 256, frames = o.frames > 0 ? o.frames : 3;
  limner::HeadlessHandle context = limner::make_headless(w, h);
  if (!context) {
    std::fprintf(stderr, "headless context: %s\n", limner::last_error().c_str());
    return 1;
  }
  std::vector<uint8_t> rgba(size_t(w) * h * 4);
  {
    limner::RendererHandle renderer = open_renderer(o.pack, o.view);
    if (!renderer) return 1;
    for (int frame = 0; frame < frames; ++frame) {
      turn(o, renderer.get(), 10.0f * float(frame));
      if (limner_render(renderer.get(), w, h) != LIMNER_OK) {
        std::fprintf(stderr, "render: %s\n", limner::last_error().c_str());
        return 1;
      }
    }
    if (limner_headless_read_rgba(context.get(), rgba.data()) != LIMNER_OK) {
      std::fprintf(stderr, "read: %s\n", limner::last_error().c_str());
      return 1;
    }
  }                                         // the renderer goes before its context
  uint64_t hash = 14695981039346656037ull;  // FNV-1a of the last frame's pixels
  size_t lit = 0;                           // pixels that are not the black background
  for (size_t i = 0; i < rgba.size(); ++i) hash = (hash ^ rgba[i]) * 1099511628211ull;
  for (size_t i = 0; i < rgba.size(); i += 4) lit += (rgba[i] | rgba[i + 1] | rgba[i + 2]) != 0;
  std::printf("limner %s, %s\n%d frames of %dx%d, last frame: %zu lit pixels, fnv1a64 %016llx\n", limner_version(),
              limner_headless_description(context.get()), frames, w, h, lit, static_cast<unsigned long long>(hash));
  if (o.out && limner_write_png(o.out, w, h, rgba.data()) != LIMNER_OK) {
    std::fprintf(stderr, "%s: %s\n", o.out, limner::last_error().c_str());
    return 1;
  }
  if (lit == 0) {
    std::fprintf(stderr, "%s: the last frame is empty\n", o.pack);
    return 1;
  }
  return 0;
}

#if LIMNER_EMBED_HAVE_GLFW
int run_window(const Options& o) {
  if (!glfwInit()) return 1;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(512, 512, "limner embed sample", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "no OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  int code = 0;
  {
    limner::RendererHandle renderer = open_renderer(o.pack, o.view);
    if (!renderer) code = 1;
    for (int frame = 0; renderer && !glfwWindowShouldClose(window) && (o.frames == 0 || frame < o.frames); ++frame) {
      glfwPollEvents();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      turn(o, renderer.get(), float(glfwGetTime()) * 10.0f);
      if (w > 0 && h > 0 && limner_render(renderer.get(), w, h) != LIMNER_OK) {
        std::fprintf(stderr, "render: %s\n", limner::last_error().c_str());
        code = 1;
        break;
      }
      glfwSwapBuffers(window);
    }
  }  // the renderer goes before its context
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr, "usage: %s PACK [--view NAME] [--frames N] [--headless [--out FRAME.png]]\n", argv[0]);
    return 2;
  }
#if LIMNER_EMBED_HAVE_GLFW
  if (!o.headless) return run_window(o);
#else
  if (!o.headless) std::fprintf(stderr, "built without GLFW: rendering headless\n");
#endif
  return run_headless(o);
}
