// limner-play view's input: the wheel, keys and mouse drags (view_app.h).
#include "view_app.h"

#ifdef LIMNER_HAVE_IMGUI
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "limner/exit_codes.h"
#include "play_common.h"

namespace limner::play::viewer {

namespace {

bool ui_wants_mouse() {
#ifdef LIMNER_HAVE_IMGUI
  return ImGui::GetIO().WantCaptureMouse;
#else
  return false;
#endif
}

}  // namespace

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

}  // namespace limner::play::viewer
