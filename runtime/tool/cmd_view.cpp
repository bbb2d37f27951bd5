// limner-play view: a GLFW window on the runtime's C API. Mouse: left drag orbits (volume) or
// pans (slice), right drag / wheel zooms, middle drag pans. A Dear ImGui panel switches modes,
// moves and tilts the plane, toggles objects and edits their parameters and opacity ramps live.
// Keys: S slice, V volume, X/Y/Z plane axis, PgUp/PgDn move the plane, 1-9 toggle objects, ] and [
// step to the pack's next and previous named view, Esc quit. The panel saves a view or the look
// into the pack (view_state.h); --script drives the same actions for tests.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#ifdef LIMNER_HAVE_IMGUI
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#endif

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
#include "view_state.h"

namespace limner::play {
namespace {

struct ViewArgs {
  std::string pack;
  std::string size = "1024x768";
  int exit_after = 0;      // frames; 0 = run until closed (for tests under Xvfb)
  std::string screenshot;  // PNG of the last rendered frame (without the panel) before exiting
  std::string script;      // one action a frame, then close (tests; see run_script_line)
  int benchmark = 0;       // frames of a scripted orbit (volume) or plane sweep (slice), then exit
  SceneOptions scene;
};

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
  // Named views and saving (view_state.h).
  std::string pack_path;
  std::optional<SavablePack> savable;          // the pack as opened: its views and fingerprint
  std::vector<limner_object_params> defaults;  // the pack's object parameters
  int current_view = -1;
  char save_name[64] = "";
  std::string message;  // the last save's outcome, shown in the panel
  int failed_exit = 0;  // exit code of the last failed action (scripts)
};

float extent(const App& a, int i) { return float(a.info.dims[i]) * a.info.spacing[i]; }

void apply_camera(App& a) {
  limner_set_orbit(a.r, a.yaw, a.pitch, a.distance);
  if (a.pan[0] != 0 || a.pan[1] != 0) {
    limner_camera c{};
    limner_get_camera(a.r, &c);
    float f[3] = {c.target[0] - c.eye[0], c.target[1] - c.eye[1], c.target[2] - c.eye[2]};
    const float up[3] = {0, 0, 1};
    float right[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    const float rl = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]) + 1e-9f;
    const float fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) + 1e-9f;
    float u[3] = {right[1] * f[2] - right[2] * f[1], right[2] * f[0] - right[0] * f[2],
                  right[0] * f[1] - right[1] * f[0]};
    for (int i = 0; i < 3; ++i) {
      const float d = a.pan[0] * right[i] / rl + a.pan[1] * u[i] / (rl * fl);
      c.eye[i] += d;
      c.target[i] += d;
    }
    limner_set_camera(a.r, &c);
  }
}

void apply_plane(App& a) {
  float n[3] = {0, 0, 0};
  n[a.axis] = 1;
  const int u = (a.axis + 1) % 3, v = (a.axis + 2) % 3;
  n[u] = std::tan(a.tilt[0] * 3.14159265f / 180.0f);
  n[v] = std::tan(a.tilt[1] * 3.14159265f / 180.0f);
  float p[3] = {extent(a, 0) * 0.5f, extent(a, 1) * 0.5f, extent(a, 2) * 0.5f};
  p[a.axis] = a.plane_pos * extent(a, a.axis);
  limner_set_plane(a.r, p, n);
  limner_set_slice_view(a.r, a.slice_pan[0], a.slice_pan[1], a.slice_zoom, a.slice_rotation);
}

void apply_cutaways(App& a) {
  float point[3] = {0, 0, 0}, normal[3] = {0, 0, 0};
  point[a.clip_axis] = a.clip_pos * extent(a, a.clip_axis);
  normal[a.clip_axis] = a.clip_flip ? -1.0f : 1.0f;
  limner_set_clip_plane(a.r, 0, point, normal, a.clip ? 1 : 0);
  float c[3], radii[3];
  for (int i = 0; i < 3; ++i)
    c[i] = a.ell_center[i] * extent(a, i), radii[i] = std::max(a.ell_radii[i], 0.01f) * extent(a, i);
  limner_set_cutaway_ellipsoid(a.r, c, radii, a.ell_falloff, a.ellipsoid ? 1 : 0);
}

void apply_ramp(App& a, uint32_t table) {
  uint32_t n = 0, g = 0, t = 0;
  if (limner_get_opacity_table_shape(a.r, &n, &g, &t) != LIMNER_OK || table >= t) return;
  const Ramp& rp = a.ramps[table];
  std::vector<float> values(size_t(n) * g);
  for (uint32_t gi = 0; gi < g; ++gi)
    for (uint32_t i = 0; i < n; ++i) {
      const float x = float(i) / float(n - 1);
      values[size_t(gi) * n + i] = std::clamp((x - rp.lo) / std::max(rp.hi - rp.lo, 1e-3f), 0.0f, 1.0f) * rp.top;
    }
  limner_set_opacity_table(a.r, table, values.data(), values.size());
}

void toggle_object(App& a, uint32_t i) {
  limner_object_params p{};
  if (limner_get_object_params(a.r, i, &p) != LIMNER_OK) return;
  p.visible = !p.visible;
  limner_set_object_params(a.r, i, &p);
  a.dirty = true;
}

// The panel's controls from the renderer's state (after a view was applied).
void sync_from_renderer(App& a) {
  limner_mode mode = LIMNER_MODE_VOLUME;
  limner_get_mode(a.r, &mode);
  a.mode = mode;
  limner_camera cam{};
  limner_get_camera(a.r, &cam);
  orbit_of_camera(a.pack, cam, a.yaw, a.pitch, a.distance);
  a.pan[0] = a.pan[1] = 0;
  float p[3], n[3];
  limner_get_plane(a.r, p, n);
  a.axis = int(std::max_element(n, n + 3, [](float x, float y) { return std::fabs(x) < std::fabs(y); }) - n);
  a.plane_pos = std::clamp(p[a.axis] / std::max(extent(a, a.axis), 1e-6f), 0.0f, 1.0f);
  const float na = std::fabs(n[a.axis]) > 1e-6f ? n[a.axis] : 1.0f;
  a.tilt[0] = std::atan(n[(a.axis + 1) % 3] / na) * 180.0f / 3.14159265f;
  a.tilt[1] = std::atan(n[(a.axis + 2) % 3] / na) * 180.0f / 3.14159265f;
  limner_get_slice_view(a.r, &a.slice_pan[0], &a.slice_pan[1], &a.slice_zoom, &a.slice_rotation);
  limner_get_sample_distance(a.r, &a.sample_distance);
  int view_relative = 1, enabled = 0;
  limner_get_light(a.r, a.light, &view_relative);
  limner_get_clip_plane(a.r, 0, p, n, &enabled);
  a.clip = enabled != 0;
  if (a.clip) {
    a.clip_axis = int(std::max_element(n, n + 3, [](float x, float y) { return std::fabs(x) < std::fabs(y); }) - n);
    a.clip_pos = p[a.clip_axis] / std::max(extent(a, a.clip_axis), 1e-6f);
    a.clip_flip = n[a.clip_axis] < 0;
  }
  float c[3], radii[3];
  limner_get_cutaway_ellipsoid(a.r, c, radii, &a.ell_falloff, &enabled);
  a.ellipsoid = enabled != 0;
  for (int i = 0; a.ellipsoid && i < 3; ++i)
    a.ell_center[i] = c[i] / std::max(extent(a, i), 1e-6f), a.ell_radii[i] = radii[i] / std::max(extent(a, i), 1e-6f);
}

bool show_view(App& a, int index) {
  const auto& list = a.savable->views.views;
  if (index < 0 || size_t(index) >= list.size()) return false;
  if (!apply_view(list[size_t(index)], a.pack, a.r, a.defaults)) return false;
  a.current_view = index;
  sync_from_renderer(a);
  a.message = "view '" + list[size_t(index)].name + "'";
  a.dirty = true;
  return true;
}

void step_view(App& a, int delta) {
  const int n = int(a.savable->views.views.size());
  if (n == 0) return;
  show_view(a, ((a.current_view < 0 ? (delta > 0 ? -1 : 0) : a.current_view) + delta + n) % n);
}

// After a save the pack on disk is the new one: reopen it, so the next save compares against it.
void reopen(App& a) {
  auto again = open_savable(a.pack_path);
  if (again) a.savable = std::move(*again);
}

void report(App& a, const std::string& text, int exit) {
  a.message = text;
  a.failed_exit = exit;
  std::fprintf(exit ? stderr : stdout, "limner-play: view: %s\n", text.c_str());
}

void save_view_named(App& a, const std::string& name) {
  views::ViewSet set = a.savable->views;
  if (std::string why = views::check_new_name(set, name); !why.empty()) return report(a, why, kExitUsage);
  set.views.push_back(capture_view(a.pack, a.r, a.defaults, name));
  if (Status s = save_views(*a.savable, set); !s) return report(a, s.error().message, exit_code(s.error().code));
  reopen(a);
  a.current_view = int(set.views.size()) - 1;
  report(a, "saved view '" + name + "' into " + a.pack_path, 0);
}

void save_the_look(App& a) {
  if (Status s = save_look(*a.savable, a.r); !s) return report(a, s.error().message, exit_code(s.error().code));
  reopen(a);
  // What the saved OBJS now holds is the baseline of later views (cutaway is not in OBJS).
  for (uint32_t i = 0; i < a.defaults.size(); ++i) {
    const int cutaway = a.defaults[i].cutaway;
    limner_get_object_params(a.r, i, &a.defaults[i]);
    a.defaults[i].cutaway = cutaway;
  }
  report(a, "saved the look (OBJS, OTFN) into " + a.pack_path, 0);
}

App* app_of(GLFWwindow* w) { return static_cast<App*>(glfwGetWindowUserPointer(w)); }

bool ui_wants_mouse() {
#ifdef LIMNER_HAVE_IMGUI
  return ImGui::GetIO().WantCaptureMouse;
#else
  return false;
#endif
}

void on_scroll(GLFWwindow* w, double, double dy) {
  if (ui_wants_mouse()) return;
  App& a = *app_of(w);
  const float f = std::pow(0.9f, float(dy));
  if (a.mode == LIMNER_MODE_VOLUME)
    a.distance = std::clamp(a.distance * f, 0.1f, 10.0f), apply_camera(a);
  else
    a.slice_zoom = std::clamp(a.slice_zoom / f, 0.1f, 50.0f), apply_plane(a);
  a.dirty = true;
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
#ifdef LIMNER_HAVE_IMGUI
  if (ImGui::GetIO().WantCaptureKeyboard) return;
#endif
  if (action == GLFW_RELEASE) return;
  App& a = *app_of(w);
  if (key == GLFW_KEY_ESCAPE)
    glfwSetWindowShouldClose(w, 1);
  else if (key == GLFW_KEY_S)
    a.mode = LIMNER_MODE_SLICE, limner_set_mode(a.r, LIMNER_MODE_SLICE);
  else if (key == GLFW_KEY_V)
    a.mode = LIMNER_MODE_VOLUME, limner_set_mode(a.r, LIMNER_MODE_VOLUME);
  else if (key == GLFW_KEY_X || key == GLFW_KEY_Y || key == GLFW_KEY_Z)
    a.axis = key - GLFW_KEY_X, apply_plane(a);
  else if (key == GLFW_KEY_PAGE_UP || key == GLFW_KEY_PAGE_DOWN) {
    a.plane_pos = std::clamp(a.plane_pos + (key == GLFW_KEY_PAGE_UP ? 0.01f : -0.01f), 0.0f, 1.0f);
    apply_plane(a);
  } else if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9)
    toggle_object(a, uint32_t(key - GLFW_KEY_1));
  else if (key == GLFW_KEY_RIGHT_BRACKET)
    step_view(a, +1);
  else if (key == GLFW_KEY_LEFT_BRACKET)
    step_view(a, -1);
  else
    return;
  a.dirty = true;
}

void handle_drag(GLFWwindow* w, App& a) {
  double x, y;
  glfwGetCursorPos(w, &x, &y);
  const float dx = float(x - a.last_x), dy = float(y - a.last_y);
  a.last_x = x, a.last_y = y;
  if ((dx == 0 && dy == 0) || ui_wants_mouse()) return;
  const bool left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool middle = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  if (!left && !right && !middle) return;
  int ww, wh;
  glfwGetWindowSize(w, &ww, &wh);
  const float mm_per_px = std::max({extent(a, 0), extent(a, 1), extent(a, 2)}) / float(std::max(wh, 1));
  if (a.mode == LIMNER_MODE_VOLUME) {
    if (left) a.yaw -= dx * 0.4f, a.pitch = std::clamp(a.pitch + dy * 0.4f, -89.0f, 89.0f);
    if (right) a.distance = std::clamp(a.distance * std::pow(1.01f, dy), 0.1f, 10.0f);
    if (middle) a.pan[0] -= dx * mm_per_px * a.distance, a.pan[1] += dy * mm_per_px * a.distance;
    apply_camera(a);
  } else {
    if (left || middle)
      a.slice_pan[0] -= dx * mm_per_px / a.slice_zoom, a.slice_pan[1] += dy * mm_per_px / a.slice_zoom;
    if (right) a.slice_zoom = std::clamp(a.slice_zoom * std::pow(0.99f, dy), 0.1f, 50.0f);
    apply_plane(a);
  }
  a.dirty = true;
}

#ifdef LIMNER_HAVE_IMGUI
void panel(App& a) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 560), ImGuiCond_FirstUseEver);
  ImGui::Begin("limner");
  bool changed = false;
  if (ImGui::RadioButton("slice", a.mode == LIMNER_MODE_SLICE)) a.mode = LIMNER_MODE_SLICE, changed = true;
  ImGui::SameLine();
  if (ImGui::RadioButton("volume", a.mode == LIMNER_MODE_VOLUME)) a.mode = LIMNER_MODE_VOLUME, changed = true;
  if (changed) limner_set_mode(a.r, limner_mode(a.mode));
  if (ImGui::CollapsingHeader("plane", ImGuiTreeNodeFlags_DefaultOpen)) {
    bool p = ImGui::Combo("axis", &a.axis, "x (sagittal)\0y (coronal)\0z (axial)\0");
    p |= ImGui::SliderFloat("position", &a.plane_pos, 0, 1);
    p |= ImGui::SliderFloat2("tilt", a.tilt, -60, 60, "%.0f deg");
    p |= ImGui::SliderFloat("rotate", &a.slice_rotation, -180, 180, "%.0f deg");
    if (p) apply_plane(a), changed = true;
  }
  if (ImGui::CollapsingHeader("rendering")) {
    if (ImGui::SliderFloat("sample distance", &a.sample_distance, 0.25f, 2.0f, "%.2f voxel"))
      limner_set_sample_distance(a.r, a.sample_distance), changed = true;
    if (ImGui::SliderFloat3("light", a.light, -1, 1)) {
      if (std::fabs(a.light[0]) + std::fabs(a.light[1]) + std::fabs(a.light[2]) > 1e-3f)
        limner_set_light(a.r, a.light, 1);
      changed = true;
    }
  }
  if (ImGui::CollapsingHeader("cutaways")) {
    bool c = ImGui::Checkbox("clip plane", &a.clip);
    c |= ImGui::Combo("clip axis", &a.clip_axis, "x\0y\0z\0");
    c |= ImGui::SliderFloat("clip position", &a.clip_pos, 0, 1);
    c |= ImGui::Checkbox("keep the far side", &a.clip_flip);
    c |= ImGui::Checkbox("ellipsoid", &a.ellipsoid);
    c |= ImGui::SliderFloat3("centre", a.ell_center, 0, 1);
    c |= ImGui::SliderFloat3("radii", a.ell_radii, 0.01f, 1);
    c |= ImGui::SliderFloat("falloff", &a.ell_falloff, 0, 1);
    if (c) apply_cutaways(a), changed = true;
  }
  if (ImGui::CollapsingHeader("opacity tables")) {
    for (uint32_t t = 0; t < a.ramps.size(); ++t) {
      ImGui::PushID(int(t));
      ImGui::Text("table %u", t);
      Ramp& rp = a.ramps[t];
      bool c = ImGui::SliderFloat("from", &rp.lo, 0, 1);
      c |= ImGui::SliderFloat("to", &rp.hi, 0, 1);
      c |= ImGui::SliderFloat("max", &rp.top, 0, 1);
      if (c) apply_ramp(a, t), changed = true;
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("objects", ImGuiTreeNodeFlags_DefaultOpen)) {
    const uint32_t n = limner_renderer_object_count(a.r);
    for (uint32_t i = 0; i < n; ++i) {
      limner_object_info info{};
      limner_pack_object_info(a.pack, i, &info);
      limner_object_params p{};
      limner_get_object_params(a.r, i, &p);
      ImGui::PushID(int(i));
      bool visible = p.visible != 0, cut = p.cutaway != 0;
      bool c = ImGui::Checkbox("##visible", &visible);
      ImGui::SameLine();
      if (ImGui::TreeNode("object", "%s", info.name[0] ? info.name : "(unnamed)")) {
        c |= ImGui::SliderFloat("opacity", &p.opacity, 0, 2);
        c |= ImGui::SliderFloat("render scale", &p.render_scale, 0.25f, 32, "%.2f", ImGuiSliderFlags_Logarithmic);
        c |= ImGui::SliderFloat("ambient", &p.ambient, 0, 1.5f);
        c |= ImGui::SliderFloat("diffuse", &p.diffuse, 0, 1.5f);
        c |= ImGui::ColorEdit3("silhouette", p.silhouette_rgb);
        c |= ImGui::SliderFloat("strength", &p.silhouette_strength, 0, 1);
        c |= ImGui::Checkbox("cut by the ellipsoid", &cut);
        ImGui::TreePop();
      }
      if (c) {
        p.visible = visible, p.cutaway = cut;
        limner_set_object_params(a.r, i, &p);
        changed = true;
      }
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("views", ImGuiTreeNodeFlags_DefaultOpen)) {
    const auto& list = a.savable->views.views;
    for (size_t i = 0; i < list.size(); ++i)
      if (ImGui::Selectable(list[i].name.c_str(), a.current_view == int(i))) show_view(a, int(i));
    if (list.empty()) ImGui::TextDisabled("no views yet ([ and ] step through them)");
    ImGui::InputText("name", a.save_name, sizeof a.save_name);
    if (ImGui::Button("Save view...")) save_view_named(a, a.save_name);
    ImGui::SameLine();
    if (ImGui::Button("Save look")) save_the_look(a);
    if (!a.message.empty()) ImGui::TextWrapped("%s", a.message.c_str());
  }
  ImGui::Text("%.1f ms per UI frame", 1000.0f / std::max(ImGui::GetIO().Framerate, 1.0f));
  ImGui::End();
  if (changed) a.dirty = true;
}
#endif

// One line of a --script: save-view NAME | save-look | next-view | previous-view | view NAME |
// hide NAME | show NAME | opacity NAME VALUE | orbit YAW PITCH DISTANCE. False on a bad line.
bool run_script_line(App& a, const std::string& line) {
  std::istringstream in(line);
  std::string verb, rest;
  in >> verb;
  std::getline(in >> std::ws, rest);
  auto object = [&](const std::string& name) {
    const int32_t i = limner_pack_find_object(a.pack, name.c_str());
    if (i < 0) std::fprintf(stderr, "limner-play: view: --script: no object named '%s'\n", name.c_str());
    return i;
  };
  if (verb.empty() || verb[0] == '#') return true;
  if (verb == "save-view")
    save_view_named(a, rest);
  else if (verb == "save-look")
    save_the_look(a);
  else if (verb == "next-view")
    step_view(a, +1);
  else if (verb == "previous-view")
    step_view(a, -1);
  else if (verb == "view") {
    const auto& list = a.savable->views.views;
    const auto it = std::find_if(list.begin(), list.end(), [&](const auto& v) { return v.name == rest; });
    if (it == list.end() || !show_view(a, int(it - list.begin()))) return false;
  } else if (verb == "hide" || verb == "show") {
    const int32_t i = object(rest);
    limner_object_params p{};
    if (i < 0 || limner_get_object_params(a.r, uint32_t(i), &p) != LIMNER_OK) return false;
    p.visible = verb == "show";
    limner_set_object_params(a.r, uint32_t(i), &p);
  } else if (verb == "opacity") {
    const size_t space = rest.rfind(' ');
    std::vector<float> v;
    if (space == std::string::npos || !parse_floats(rest.substr(space + 1), v, 1, 1)) return false;
    const int32_t i = object(rest.substr(0, space));
    limner_object_params p{};
    if (i < 0 || limner_get_object_params(a.r, uint32_t(i), &p) != LIMNER_OK) return false;
    p.opacity = v[0];
    if (limner_set_object_params(a.r, uint32_t(i), &p) != LIMNER_OK) return false;
  } else if (verb == "orbit") {
    std::istringstream nums(rest);
    if (!(nums >> a.yaw >> a.pitch >> a.distance)) return false;
    a.pan[0] = a.pan[1] = 0;
    apply_camera(a);
  } else {
    return false;
  }
  a.dirty = true;
  return true;
}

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
limner_status render_preview(App& a, Progressive& prog, Framebuffer& preview, Framebuffer& full, int w, int h) {
  const int pw = std::max(1, int(w * prog.scale + 0.5)), ph = std::max(1, int(h * prog.scale + 0.5));
  preview.resize(pw, ph);
  glBindFramebuffer(GL_FRAMEBUFFER, preview.fbo);
  const double t0 = glfwGetTime();
  limner_set_sample_distance(a.r, a.sample_distance * 2);
  limner_status st = limner_render(a.r, pw, ph);
  limner_set_sample_distance(a.r, a.sample_distance);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, preview.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, full.fbo);
  glBlitFramebuffer(0, 0, pw, ph, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glFinish();
  prog.last_seconds = glfwGetTime() - t0;
  // Cost goes with the pixel count: aim the next preview at kPreviewSeconds.
  const double ideal = prog.scale * std::sqrt(kPreviewSeconds / std::max(prog.last_seconds, 1e-4));
  prog.scale = std::clamp(0.5 * prog.scale + 0.5 * ideal, kMinPreviewScale, 1.0);
  prog.last_change = glfwGetTime();
  prog.pending_full = true;
  return st;
}

// --benchmark N: N window frames of a turning camera (volume) or a moving plane (slice), each
// frame a change as a drag makes it, then the full frame once the view settles.
void benchmark_step(App& a, int frame, int frames) {
  if (frame == 0 || frame >= frames) return;  // frame 0: the full first frame; the last: settle
  if (a.mode == LIMNER_MODE_VOLUME)
    a.yaw += 360.0f / float(frames), apply_camera(a);
  else
    a.plane_pos = 0.2f + 0.6f * float(frame) / float(frames), apply_plane(a);
  a.dirty = true;
}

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
  if (auto savable = open_savable(args.pack); !savable) {  // first: the fingerprint a save compares against
    std::fprintf(stderr, "limner-play: view: %s\n", savable.error().message.c_str());
    return exit_code(savable.error().code);
  } else {
    a.savable = std::move(*savable);
  }
  if (limner_status st = limner_pack_open(args.pack.c_str(), &a.pack); st != LIMNER_OK) {
    std::fprintf(stderr, "limner-play: view: cannot open pack: %s\n", limner_last_error());
    return exit_code(Errc(int(st)));
  }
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
    a.defaults = object_defaults(a.r);
    if (!apply_scene_options(args.scene, args.pack, a.pack, a.r, a.yaw, a.pitch, a.distance)) code = kExitUsage;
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
      const auto& list = a.savable->views.views;
      for (size_t i = 0; i < list.size(); ++i)
        if (list[i].name == args.scene.view) a.current_view = int(i);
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
      if (full.resize(w, h)) a.full_now = true;
#ifdef LIMNER_HAVE_IMGUI
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      panel(a);
      ImGui::Render();
#endif
      limner_status st = LIMNER_OK;
      if (a.full_now || (prog.pending_full && !a.dirty && glfwGetTime() - prog.last_change >= kSettleSeconds)) {
        glBindFramebuffer(GL_FRAMEBUFFER, full.fbo);
        st = limner_render(a.r, w, h);
        a.full_now = a.dirty = prog.pending_full = false;
      } else if (a.dirty) {
        st = render_preview(a, prog, preview, full, w, h);
        a.dirty = false;
      }
      if (st != LIMNER_OK) {
        std::fprintf(stderr, "limner-play: view: %s\n", limner_last_error());
        code = exit_code(Errc(int(st)));
        break;
      }
      glBindFramebuffer(GL_READ_FRAMEBUFFER, full.fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
#ifdef LIMNER_HAVE_IMGUI
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
#endif
      const bool last = (args.exit_after > 0 && frame + 1 >= args.exit_after) || script_done ||
                        (args.benchmark > 0 && frame >= args.benchmark);
      if (last && !args.screenshot.empty()) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, full.fbo);
        pixels.assign(size_t(w) * h * 4, 0);
        std::vector<uint8_t> flipped(pixels.size());
        glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        for (int y = 0; y < h; ++y)
          std::copy_n(pixels.data() + size_t(h - 1 - y) * w * 4, size_t(w) * 4, flipped.data() + size_t(y) * w * 4);
        if (limner_status ps = limner_write_png(args.screenshot.c_str(), w, h, flipped.data()); ps != LIMNER_OK) {
          std::fprintf(stderr, "limner-play: view: %s\n", limner_last_error());
          code = exit_code(Errc(int(ps)));
        }
      }
      glfwSwapBuffers(window);
      if (args.benchmark > 0) bench.tick(frame, args.benchmark, a, prog, w, h);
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
