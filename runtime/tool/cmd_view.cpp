// limner-play view: a GLFW window on the runtime's C API. Mouse: left drag orbits (volume) or
// pans (slice), right drag / wheel zooms, middle drag pans. A Dear ImGui panel switches modes,
// moves and tilts the plane, toggles objects and edits their parameters and opacity ramps live.
// Keys: S slice, V volume, X/Y/Z plane axis, PgUp/PgDn move the plane, 1-9 toggle objects, ] and [
// step to the pack's next and previous named view, Esc quit. The panel saves a view or the look
// into the pack (limner.h "Named views"); --script drives the same actions for tests. This file
// runs the window; its pieces are in view_app.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "limner/exit_codes.h"
#include "play_common.h"
#include "view_app.h"

#ifdef LIMNER_HAVE_IMGUI
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#endif

namespace limner::play {
namespace {

using namespace viewer;

struct ViewArgs {
  std::string pack;
  std::string size = "1024x768";
  int exit_after = 0;      // frames; 0 = run until closed (for tests under Xvfb)
  std::string screenshot;  // PNG of the last rendered frame (without the panel) before exiting
  std::string script;      // one action a frame, then close (tests; see run_script_line)
  int benchmark = 0;       // frames of a scripted orbit (volume) or plane sweep (slice), then exit
  SceneOptions scene;
};

int run(const ViewArgs& args) {
  int width = 1024, height = 768;
  if (std::sscanf(args.size.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 || height <= 0) {
    std::fprintf(stderr, "limner-play: view: --size needs WxH\n");
    return kExitUsage;
  }
  std::vector<std::string> script;
  if (!args.script.empty()) {
    std::ifstream in(args.script);
    if (!in) {
      std::fprintf(stderr, "limner-play: view: cannot read --script %s\n", args.script.c_str());
      return kExitUnreadable;
    }
    for (std::string line; std::getline(in, line);) script.push_back(line);
  }
  App a;
  a.pack_path = args.pack;
  if (limner_status st = limner_pack_open(args.pack.c_str(), &a.pack); st != LIMNER_OK) {
    std::fprintf(stderr, "limner-play: view: cannot open pack: %s\n", limner_last_error());
    return exit_code(Errc(int(st)));
  }
  uint32_t view_count = 0;  // a VIEW section that breaks the schema is refused before any window opens
  if (limner_status st = limner_pack_view_count(a.pack, &view_count); st != LIMNER_OK) {
    std::fprintf(stderr, "limner-play: view: %s\n", limner_last_error());
    limner_pack_close(a.pack);
    return exit_code(Errc(int(st)));
  }
  a.views = view_names(a.pack);
  limner_pack_volume_info(a.pack, &a.info);
  if (!glfwInit()) {
    std::fprintf(stderr, "limner-play: view: cannot initialise GLFW (no display?)\n");
    limner_pack_close(a.pack);
    return kExitGraphics;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);  // macOS needs it for a core context
  GLFWwindow* window = glfwCreateWindow(width, height, ("limner-play view: " + args.pack).c_str(), nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "limner-play: view: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    limner_pack_close(a.pack);
    return kExitGraphics;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(args.benchmark > 0 ? 0 : 1);
  int code = 0;
  const limner_renderer_options options{};  // as `render` makes it
  if (limner_status st = limner_renderer_create(a.pack, &options, &a.r); st != LIMNER_OK) {
    std::fprintf(stderr, "limner-play: view: cannot load pack: %s\n", limner_last_error());
    code = exit_code(Errc(int(st)));
  } else {
    if (!apply_scene_options(args.scene, a.pack, a.r, a.yaw, a.pitch, a.distance)) code = kExitUsage;
  }
  if (code == 0) {
    limner_mode mode = LIMNER_MODE_VOLUME;
    limner_get_mode(a.r, &mode);
    a.mode = mode;
    limner_get_sample_distance(a.r, &a.sample_distance);
    uint32_t n = 0, g = 0, t = 0;
    limner_get_opacity_table_shape(a.r, &n, &g, &t);
    a.ramps.resize(t);
    if (!args.scene.view.empty()) {
      sync_from_renderer(a);
      for (size_t i = 0; i < a.views.size(); ++i)
        if (a.views[i] == args.scene.view) a.current_view = int(i);
    } else if (args.scene.plane.empty()) {
      apply_plane(a);
    }
    glfwSetWindowUserPointer(window, &a);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
#ifdef LIMNER_HAVE_IMGUI
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains to the callbacks installed above
    ImGui_ImplOpenGL3_Init("#version 330 core");
#endif
    // The (slow on llvmpipe) frame renders into an offscreen framebuffer only when the view
    // changed; every window frame blits it and draws the panel on top. Progressive refinement:
    // while the view changes, a preview at reduced resolution (scaled so that it renders in about
    // kPreviewSeconds) and twice the sample distance, scaled up; once nothing has changed for
    // kSettleSeconds, the full frame, exactly as `render` draws it.
    Framebuffer full, preview;
    Progressive prog;
    BenchmarkClock bench;
    std::vector<uint8_t> pixels;
    size_t script_line = 0;
    int iw = 1, ih = 1;  // the image's size: the framebuffer beside the panel
    for (int frame = 0; !glfwWindowShouldClose(window); ++frame) {
      bool script_done = false;
      if (frame > 0 && script_line < script.size()) {  // one action a frame, each drawn before the next
        if (!run_script_line(a, script[script_line])) {
          std::fprintf(stderr, "limner-play: view: --script line %zu: cannot do '%s'\n", script_line + 1,
                       script[script_line].c_str());
          code = kExitUsage;
          break;
        }
        ++script_line;
        script_done = script_line >= script.size() && args.exit_after <= 0;
        if (script_done) a.full_now = true;  // the script's last frame is the full frame, as `render` draws it
      }
      if (args.exit_after > 0 || args.benchmark > 0 || !script.empty())
        glfwPollEvents();
      else
        glfwWaitEventsTimeout(prog.pending_full ? kSettleSeconds / 2 : 0.05);
      handle_drag(window, a);
      if (args.benchmark > 0) benchmark_step(a, frame, args.benchmark);
      if (args.benchmark > 0 && frame == args.benchmark) a.full_now = true;  // the camera stopped: settle now
      int w, h;
      glfwGetFramebufferSize(window, &w, &h);
      if (w <= 0 || h <= 0) continue;
#ifdef LIMNER_HAVE_IMGUI
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      panel(a);
      ImGui::Render();
#endif
      // The image's area: the framebuffer beside the panel (window and framebuffer pixels may differ).
      int ww = 0, wh = 0;
      glfwGetWindowSize(window, &ww, &wh);
      const int px = ww > 0 ? int(std::lround(double(panel_width(ww)) * w / ww)) : 0;
      iw = std::max(1, w - px), ih = h;
      if (full.resize(iw, ih)) a.full_now = true;
      limner_status st = LIMNER_OK;
      if (a.full_now || (prog.pending_full && !a.dirty && glfwGetTime() - prog.last_change >= kSettleSeconds)) {
        glBindFramebuffer(GL_FRAMEBUFFER, full.fbo);
        st = limner_render(a.r, iw, ih);
        a.full_now = a.dirty = prog.pending_full = false;
      } else if (a.dirty) {
        st = render_preview(a, prog, preview, full, iw, ih);
        a.dirty = false;
      }
      if (st != LIMNER_OK) {
        std::fprintf(stderr, "limner-play: view: %s\n", limner_last_error());
        code = exit_code(Errc(int(st)));
        break;
      }
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
      glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, full.fbo);
      glBlitFramebuffer(0, 0, iw, ih, px, 0, px + iw, ih, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
#ifdef LIMNER_HAVE_IMGUI
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
#endif
      const bool last = (args.exit_after > 0 && frame + 1 >= args.exit_after) || script_done ||
                        (args.benchmark > 0 && frame >= args.benchmark);
      if (last && !args.screenshot.empty()) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, full.fbo);
        pixels.assign(size_t(iw) * ih * 4, 0);
        std::vector<uint8_t> flipped(pixels.size());
        glReadPixels(0, 0, iw, ih, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        for (int y = 0; y < ih; ++y)
          std::copy_n(pixels.data() + size_t(ih - 1 - y) * iw * 4, size_t(iw) * 4, flipped.data() + size_t(y) * iw * 4);
        if (limner_status ps = limner_write_png(args.screenshot.c_str(), iw, ih, flipped.data()); ps != LIMNER_OK) {
          std::fprintf(stderr, "limner-play: view: %s\n", limner_last_error());
          code = exit_code(Errc(int(ps)));
        }
      }
      glfwSwapBuffers(window);
      if (args.benchmark > 0) bench.tick(frame, args.benchmark, a, prog, iw, ih);
      if (last) break;
    }
    full.destroy();
    preview.destroy();
#ifdef LIMNER_HAVE_IMGUI
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
#endif
  }
  limner_renderer_destroy(a.r);
  glfwDestroyWindow(window);
  glfwTerminate();
  limner_pack_close(a.pack);
  if (code == 0 && a.failed_exit != 0) code = a.failed_exit;  // a scripted save that failed
  return code;
}

}  // namespace

void register_view(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand("view", "interactive window: orbit, zoom, pan, slice/volume, objects and opacity");
  cmd->add_option("pack", args->pack, "illustration pack (.limner)")->required();
  cmd->add_option("--size", args->size, "window WxH (default 1024x768)");
  cmd->add_option("--exit-after", args->exit_after, "close after N frames (tests)");
  cmd->add_option(
      "--screenshot", args->screenshot,
      "with --exit-after, --script or --benchmark: write the last rendered frame (without the panel) as PNG");
  cmd->add_option("--script", args->script,
                  "FILE of actions, one a frame, then close (tests): save-view NAME, save-look, next-view, "
                  "previous-view, view NAME, hide NAME, show NAME, opacity NAME VALUE, orbit YAW PITCH DISTANCE");
  cmd->add_option("--benchmark", args->benchmark,
                  "N window frames of a turning camera (volume) or moving plane (slice) with previews, then the full "
                  "frame; prints the moving frame rate and exits");
  add_scene_options(*cmd, args->scene);
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace limner::play
