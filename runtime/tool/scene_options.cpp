// Command-line view options shared by `render` and `view`.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "limner/view_section.h"
#include "play_common.h"

namespace limner::play {

bool parse_floats(const std::string& text, std::vector<float>& out, size_t min_n, size_t max_n) {
  out.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const float v = std::strtof(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return out.size() >= min_n && out.size() <= max_n;
}

void add_scene_options(CLI::App& cmd, SceneOptions& o) {
  cmd.add_option("--view", o.view,
                 "start from the pack's view of this name (limner-play views PACK list); other options override it");
  cmd.add_option("--mode", o.mode, "slice or volume (default volume)")->check(CLI::IsMember({"slice", "volume"}));
  cmd.add_option(
      "--camera", o.camera,
      "orbit YAW,PITCH[,DISTANCE] in degrees (default 60,25,1: three-quarter view; yaw 0 looks from +x, 90 from +y)");
  cmd.add_option("--eye", o.eye, "camera position X,Y,Z in mm (overrides --camera)");
  cmd.add_option("--target", o.target, "camera target X,Y,Z in mm (default: volume centre)");
  cmd.add_option("--up", o.up, "camera up X,Y,Z (default 0,0,1)");
  cmd.add_option("--fov", o.fov, "vertical field of view in degrees (default 30)")->check(CLI::Range(1.0f, 179.0f));
  cmd.add_option("--plane", o.plane,
                 "slice plane: AXIS=FRACTION (x|y|z, 0..1; default z=0.5) or PX,PY,PZ,NX,NY,NZ in mm");
  cmd.add_option(
      "--cut", o.cuts,
      "cutaway, repeatable: x>F / y<F ... (F = fraction of the extent), plane:PX,PY,PZ,NX,NY,NZ (mm, removes "
      "the side the normal points to), ellipsoid:CX,CY,CZ,RX,RY,RZ[,FALLOFF] (fractions of the extent)");
  cmd.add_option("--hide", o.hide, "hide the object of this name (repeatable)");
  cmd.add_option("--opacity", o.opacity, "NAME=VALUE: the object's opacity multiplier (repeatable)");
  cmd.add_option("--sample-distance", o.sample_distance, "ray step in voxels (default 0.5)")
      ->check(CLI::Range(0.05f, 8.0f));
  cmd.add_option("--background", o.background, "R,G,B[,A] in 0..1 (default 0,0,0,1)");
  cmd.add_option("--light", o.light, "direction towards the light X,Y,Z in camera space (default -0.4,0.6,1)");
  cmd.add_option("--slice-view", o.slice_view,
                 "slice mode: PAN_X,PAN_Y,ZOOM (pan in mm along the image axes; zoom 1 frames the volume)");
}

namespace {

bool bad(const std::string& what) {
  std::fprintf(stderr, "limner-play: %s\n", what.c_str());
  return false;
}

bool check(limner_status st) {
  if (st == LIMNER_OK) return true;
  return bad(limner_last_error());
}

}  // namespace

namespace {}  // namespace

void warn_missing_objects(const std::string& view, uint32_t missing) {
  if (missing > 0)
    std::fprintf(stderr, "limner-play: warning: view '%s' names %u object(s) the pack no longer has; ignoring them\n",
                 view.c_str(), missing);
}

namespace {

// --view NAME: the view, applied; false (message printed) when the pack has no such view.
bool apply_named_view(const std::string& name, limner_pack* pack, limner_renderer* r) {
  uint32_t missing = 0;
  if (!check(limner_apply_view(r, pack, name.c_str(), &missing))) return false;
  warn_missing_objects(name, missing);
  return true;
}

}  // namespace

bool apply_scene_options(const SceneOptions& o, limner_pack* pack, limner_renderer* r, float& yaw, float& pitch,
                         float& distance) {
  limner_volume_info vi{};
  if (!check(limner_pack_volume_info(pack, &vi))) return false;
  const float ext[3] = {vi.dims[0] * vi.spacing[0], vi.dims[1] * vi.spacing[1], vi.dims[2] * vi.spacing[2]};
  std::vector<float> v;
  const bool over_view = !o.view.empty();  // then only the options given change the view
  if (over_view && !apply_named_view(o.view, pack, r)) return false;

  if (!o.mode.empty() || !over_view)
    if (!check(limner_set_mode(r, o.mode == "slice" ? LIMNER_MODE_SLICE : LIMNER_MODE_VOLUME))) return false;
  if (o.sample_distance > 0 || !over_view)
    if (!check(limner_set_sample_distance(r, o.sample_distance > 0 ? o.sample_distance : 0.5f))) return false;

  yaw = 60;
  pitch = 25;
  distance = 1;
  if (over_view) {
    limner_camera cam{};
    if (!check(limner_get_camera(r, &cam))) return false;
    if (!check(limner_camera_orbit(pack, &cam, &yaw, &pitch, &distance))) return false;
  }
  if (!o.camera.empty()) {
    if (!parse_floats(o.camera, v, 2, 3)) return bad("--camera needs YAW,PITCH[,DISTANCE]");
    yaw = v[0];
    pitch = v[1];
    distance = v.size() > 2 ? v[2] : 1;
  }
  if (o.fov > 0) {  // the orbit keeps the camera's fov
    limner_camera cam{};
    if (!check(limner_get_camera(r, &cam))) return false;
    cam.fov_y_degrees = o.fov;
    if (!check(limner_set_camera(r, &cam))) return false;
  }
  if (!over_view || !o.camera.empty())
    if (!check(limner_set_orbit(r, yaw, pitch, distance))) return false;
  if (!o.eye.empty()) {
    limner_camera cam{};
    if (!check(limner_get_camera(r, &cam))) return false;
    if (!parse_floats(o.eye, v, 3, 3)) return bad("--eye needs X,Y,Z");
    for (int i = 0; i < 3; ++i) cam.eye[i] = v[size_t(i)];
    if (!o.target.empty()) {
      if (!parse_floats(o.target, v, 3, 3)) return bad("--target needs X,Y,Z");
      for (int i = 0; i < 3; ++i) cam.target[i] = v[size_t(i)];
    }
    if (!o.up.empty()) {
      if (!parse_floats(o.up, v, 3, 3)) return bad("--up needs X,Y,Z");
      for (int i = 0; i < 3; ++i) cam.up[i] = v[size_t(i)];
    }
    if (o.fov > 0) cam.fov_y_degrees = o.fov;
    if (!check(limner_set_camera(r, &cam))) return false;
  }

  if (!o.slice_view.empty()) {
    if (!parse_floats(o.slice_view, v, 3, 3) || !(v[2] > 0))
      return bad("--slice-view needs PAN_X,PAN_Y,ZOOM with ZOOM > 0");
    if (!check(limner_set_slice_view(r, v[0], v[1], v[2], 0.0f))) return false;
  }
  if (!o.plane.empty()) {
    if (o.plane.size() > 2 && o.plane[1] == '=' && (o.plane[0] == 'x' || o.plane[0] == 'y' || o.plane[0] == 'z')) {
      if (!parse_floats(o.plane.substr(2), v, 1, 1)) return bad("--plane AXIS=FRACTION needs a number");
      if (!check(limner_set_plane_axis(r, o.plane[0] - 'x', v[0]))) return false;
    } else {
      if (!parse_floats(o.plane, v, 6, 6)) return bad("--plane needs AXIS=FRACTION or PX,PY,PZ,NX,NY,NZ");
      if (!check(limner_set_plane(r, v.data(), v.data() + 3))) return false;
    }
  }

  int slot = 0;
  if (over_view && !o.cuts.empty()) {  // --cut replaces the view's cutaways
    const float zero[3] = {0, 0, 0};
    for (int i = 0; i < LIMNER_MAX_CLIP_PLANES; ++i)
      if (!check(limner_set_clip_plane(r, i, zero, zero, 0))) return false;
    if (!check(limner_set_cutaway_ellipsoid(r, zero, zero, 0, 0))) return false;
  }
  for (const std::string& cut : o.cuts) {
    if (cut.rfind("ellipsoid:", 0) == 0) {
      if (!parse_floats(cut.substr(10), v, 6, 7)) return bad("--cut ellipsoid: needs CX,CY,CZ,RX,RY,RZ[,FALLOFF]");
      float c[3], rad[3];
      for (int i = 0; i < 3; ++i) {
        c[i] = v[size_t(i)] * ext[i];
        rad[i] = v[size_t(i) + 3] * ext[i];
      }
      if (!check(limner_set_cutaway_ellipsoid(r, c, rad, v.size() > 6 ? v[6] : 0.2f, 1))) return false;
      continue;
    }
    if (slot >= LIMNER_MAX_CLIP_PLANES) return bad("at most 4 clip planes");
    float point[3] = {ext[0] * 0.5f, ext[1] * 0.5f, ext[2] * 0.5f}, normal[3] = {0, 0, 0};
    if (cut.rfind("plane:", 0) == 0) {
      if (!parse_floats(cut.substr(6), v, 6, 6)) return bad("--cut plane: needs PX,PY,PZ,NX,NY,NZ");
      for (int i = 0; i < 3; ++i) {
        point[i] = v[size_t(i)];
        normal[i] = v[size_t(i) + 3];
      }
    } else if (cut.size() > 2 && (cut[0] == 'x' || cut[0] == 'y' || cut[0] == 'z') &&
               (cut[1] == '>' || cut[1] == '<')) {
      if (!parse_floats(cut.substr(2), v, 1, 1)) return bad("--cut AXIS>F needs a fraction");
      const int axis = cut[0] - 'x';
      point[axis] = v[0] * ext[axis];
      normal[axis] = cut[1] == '>' ? 1.0f : -1.0f;
    } else {
      return bad("--cut '" + cut + "' is not x>F, plane:..., or ellipsoid:...");
    }
    if (!check(limner_set_clip_plane(r, slot++, point, normal, 1))) return false;
  }

  auto find = [&](const std::string& name) -> int32_t {
    const int32_t i = limner_pack_find_object(pack, name.c_str());
    if (i < 0) bad("no object named '" + name + "' in the pack");
    return i;
  };
  for (const std::string& name : o.hide) {
    const int32_t i = find(name);
    if (i < 0) return false;
    limner_object_params p{};
    if (!check(limner_get_object_params(r, uint32_t(i), &p))) return false;
    p.visible = 0;
    if (!check(limner_set_object_params(r, uint32_t(i), &p))) return false;
  }
  for (const std::string& item : o.opacity) {
    const size_t eq = item.rfind('=');
    if (eq == std::string::npos || !parse_floats(item.substr(eq + 1), v, 1, 1) || v[0] < 0)
      return bad("--opacity needs NAME=VALUE");
    const int32_t i = find(item.substr(0, eq));
    if (i < 0) return false;
    limner_object_params p{};
    if (!check(limner_get_object_params(r, uint32_t(i), &p))) return false;
    p.opacity = v[0];
    if (!check(limner_set_object_params(r, uint32_t(i), &p))) return false;
  }
  if (!o.background.empty()) {
    if (!parse_floats(o.background, v, 3, 4)) return bad("--background needs R,G,B[,A]");
    if (v.size() == 3) v.push_back(1);
    if (!check(limner_set_background(r, v.data()))) return false;
  }
  if (!o.light.empty()) {
    if (!parse_floats(o.light, v, 3, 3)) return bad("--light needs X,Y,Z");
    if (!check(limner_set_light(r, v.data(), 1))) return false;
  }
  return true;
}

}  // namespace limner::play
