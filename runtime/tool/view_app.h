// limner-play view's pieces (cmd_view.cpp runs the window): the state the window, the panel, the
// input and the scripts share, the actions they all take, and the progressive frames.
#pragma once

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#include <string>
#include <vector>

#include "limner/limner.h"

namespace limner::play::viewer {

struct Ramp {
  float lo = 0.3f, hi = 1.0f, top = 0.6f;
};

struct App {
  limner_pack* pack = nullptr;
  limner_renderer* r = nullptr;
  float yaw = 60, pitch = 25, distance = 1;
  float pan[2] = {0, 0};  // volume: target offset along the camera's right/up (mm)
  int mode = LIMNER_MODE_VOLUME;
  int axis = 2;
  float plane_pos = 0.5f, tilt[2] = {0, 0};
  float slice_pan[2] = {0, 0}, slice_zoom = 1, slice_rotation = 0;
  float sample_distance = 0.5f;
  float light[3] = {-0.4f, 0.6f, 1.0f};
  bool clip = false;
  int clip_axis = 0;
  float clip_pos = 0.5f;
  bool clip_flip = false;
  bool ellipsoid = false;
  float ell_center[3] = {0.5f, 0.5f, 0.5f}, ell_radii[3] = {0.3f, 0.3f, 0.3f}, ell_falloff = 0.2f;
  std::vector<Ramp> ramps;
  bool dirty = true;     // the view changed: a preview now, the full frame once it settles
  bool full_now = true;  // the next frame is the full frame (start, resize)
  double last_x = 0, last_y = 0;
  limner_volume_info info{};
  // Named views and saving (limner.h "Named views").
  std::string pack_path;
  std::vector<std::string> views;  // the pack's named views, in order
  int current_view = -1;
  char save_name[64] = "";
  std::string message;  // the last save's outcome, shown in the panel
  int failed_exit = 0;  // exit code of the last failed action (scripts)
};

inline float extent(const App& a, int i) { return float(a.info.dims[i]) * a.info.spacing[i]; }
inline App* app_of(GLFWwindow* w) { return static_cast<App*>(glfwGetWindowUserPointer(w)); }

// ---- actions (view_actions.cpp): the renderer from the App's controls, and back ----
void apply_camera(App& a);
void apply_plane(App& a);
void apply_cutaways(App& a);
void apply_ramp(App& a, uint32_t table);
void toggle_object(App& a, uint32_t i);
void sync_from_renderer(App& a);  // the controls from the renderer's state (after a view was applied)
// The outcome of an action: shown in the panel, printed, and (exit != 0) the scripts' exit code.
void report(App& a, const std::string& text, int exit);
std::vector<std::string> view_names(const limner_pack* pack);
bool show_view(App& a, int index);
void step_view(App& a, int delta);
void save_view_named(App& a, const std::string& name);
void save_the_look(App& a);

// ---- input (view_input.cpp): GLFW callbacks and mouse drags ----
void on_scroll(GLFWwindow* w, double dx, double dy);
void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);
void handle_drag(GLFWwindow* w, App& a);

// ---- the Dear ImGui panel (view_panel.cpp), docked at the left edge ----
void panel(App& a);
int panel_width(int window_width);  // window pixels the panel takes (0 without ImGui); the image gets the rest

// ---- scripts (view_script.cpp) ----
// One line of a --script: save-view NAME | save-look | next-view | previous-view | view NAME |
// hide NAME | show NAME | opacity NAME VALUE | orbit YAW PITCH DISTANCE. False on a bad line.
bool run_script_line(App& a, const std::string& line);

// ---- progressive frames (view_frames.cpp) ----
constexpr double kPreviewSeconds = 1.0 / 25;  // what a preview may take: leaves room for 15+ window fps
constexpr double kSettleSeconds = 0.15;       // no change for this long: render the full frame
constexpr double kMinPreviewScale = 0.125;    // 128 x 128 in a 1024 x 1024 window

struct Framebuffer {
  GLuint fbo = 0, colour = 0;
  int width = 0, height = 0;
  bool resize(int w, int h) {  // true when it changed
    if (w == width && h == height) return false;
    if (!fbo) glGenFramebuffers(1, &fbo), glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    width = w, height = h;
    return true;
  }
  void destroy() {
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &colour);
  }
};

struct Progressive {
  double scale = 0.5;       // preview resolution / window resolution, adapted to kPreviewSeconds
  double last_change = 0;   // glfwGetTime() of the last preview
  double last_seconds = 0;  // what the last preview took
  bool pending_full = false;
};

// One preview: reduced resolution and twice the sample distance, scaled up into `full`.
limner_status render_preview(App& a, Progressive& prog, Framebuffer& preview, Framebuffer& full, int w, int h);
// --benchmark N: N window frames of a turning camera (volume) or a moving plane (slice), each
// frame a change as a drag makes it, then the full frame once the view settles.
void benchmark_step(App& a, int frame, int frames);
struct BenchmarkClock {
  double start = 0, moving_end = 0;
  void tick(int frame, int frames, const App& a, const Progressive& prog, int w, int h) {
    const double now = glfwGetTime();
    if (frame == 1) start = now;  // after the first (full) frame: the moving frames 2..frames-1
    if (frame == frames - 1) moving_end = now;
    if (frame == frames)
      std::printf(
          "view benchmark: %dx%d %s, moving: %.1f window frames/s over %d (preview scale %.2f, last preview "
          "%.3f s, sample distance x2); still: full frame %.3f s\n",
          w, h, a.mode == LIMNER_MODE_VOLUME ? "volume" : "slice", (frames - 2) / (moving_end - start), frames - 2,
          prog.scale, prog.last_seconds, now - moving_end);
  }
};

}  // namespace limner::play::viewer
