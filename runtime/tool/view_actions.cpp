// limner-play view's actions: the renderer from the window's controls and back, named views,
// saves (view_app.h).
#include "view_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "limner/exit_codes.h"
#include "play_common.h"

namespace limner::play::viewer {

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
  limner_camera_orbit(a.pack, &cam, &a.yaw, &a.pitch, &a.distance);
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

void report(App& a, const std::string& text, int exit) {
  a.message = text;
  a.failed_exit = exit;
  std::fprintf(exit ? stderr : stdout, "limner-play: view: %s\n", text.c_str());
}

void report_failure(App& a, limner_status st) { report(a, limner_last_error(), exit_code(Errc(int(st)))); }

// The pack's view names (after a save the pack reads the new file).
std::vector<std::string> view_names(const limner_pack* pack) {
  std::vector<std::string> out;
  uint32_t n = 0;
  if (limner_pack_view_count(pack, &n) != LIMNER_OK) return out;
  for (uint32_t i = 0; i < n; ++i) {
    const char* name = nullptr;
    if (limner_pack_view_name(pack, i, &name) == LIMNER_OK) out.emplace_back(name);
  }
  return out;
}

bool show_view(App& a, int index) {
  if (index < 0 || size_t(index) >= a.views.size()) return false;
  const std::string& name = a.views[size_t(index)];
  uint32_t missing = 0;
  if (limner_status st = limner_apply_view(a.r, a.pack, name.c_str(), &missing); st != LIMNER_OK) {
    report_failure(a, st);
    return false;
  }
  warn_missing_objects(name, missing);
  a.current_view = index;
  sync_from_renderer(a);
  a.message = "view '" + name + "'";
  a.dirty = true;
  return true;
}

void step_view(App& a, int delta) {
  const int n = int(a.views.size());
  if (n == 0) return;
  show_view(a, ((a.current_view < 0 ? (delta > 0 ? -1 : 0) : a.current_view) + delta + n) % n);
}

void save_view_named(App& a, const std::string& name) {
  if (limner_status st = limner_save_view(a.pack, a.r, name.c_str()); st != LIMNER_OK) return report_failure(a, st);
  a.views = view_names(a.pack);
  a.current_view = int(a.views.size()) - 1;
  report(a, "saved view '" + name + "' into " + a.pack_path, 0);
}

void save_the_look(App& a) {
  if (limner_status st = limner_save_look(a.pack, a.r); st != LIMNER_OK) return report_failure(a, st);
  report(a, "saved the look (OBJS, OTFN) into " + a.pack_path, 0);
}

}  // namespace limner::play::viewer
