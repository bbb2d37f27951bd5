// The smallest host application embedding the Limner runtime: a GLFW window whose OpenGL 3.3
// core context the renderer draws into, turning slowly around the volume.
//   limner_embed_sample PACK [--frames N]
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "limner/limner.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PACK [--frames N]\n", argv[0]);
    return 2;
  }
  const int frames = argc > 3 && std::strcmp(argv[2], "--frames") == 0 ? std::atoi(argv[3]) : 0;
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
    limner::PackHandle pack = limner::open_pack(argv[1]);
    limner::RendererHandle renderer = pack ? limner::make_renderer(pack) : limner::RendererHandle();
    if (!renderer) {
      std::fprintf(stderr, "%s: %s\n", argv[1], limner::last_error().c_str());
      code = 1;
    }
    for (int frame = 0; renderer && !glfwWindowShouldClose(window) && (frames == 0 || frame < frames); ++frame) {
      glfwPollEvents();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      limner_set_orbit(renderer.get(), -60.0f + float(glfwGetTime()) * 10.0f, 25.0f, 1.0f);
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
