// The C API over PackReader and Renderer. Every entry point catches everything: no exception
// crosses into C.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "c_api_internal.h"
#include "limner/pack_views.h"
#include "renderer.h"
#include "scene.h"

namespace limner::capi {
namespace {
thread_local std::string g_last_error;
}

limner_status fail(limner_status status, const std::string& message) {
  g_last_error = message;
  return status;
}

}  // namespace limner::capi

using limner::capi::fail;
using limner::capi::guarded;

namespace {

// Every section's checksum at open, also of sections the player does not read (MASK, META): a
// damaged pack is refused as a whole; xxHash64 is cheap beside the upload (docs/runtime.md).
constexpr limner::ReaderOptions kOpenOptions{.verify_checksums = true};

limner_status finish_open(limner::Result<limner::PackReader> reader, limner_pack** out,
                          std::optional<limner::PackFingerprint> opened = std::nullopt) {
  if (!reader) return fail(reader.error());
  auto pack = std::make_unique<limner_pack>(limner_pack{std::move(reader).value(), {}, {}, {}, opened});
  if (pack->reader.find(limner::pack::kKindObjects)) {  // a pack whose objects cannot be read does not open
    auto objects = limner::read_objects(pack->reader);
    if (!objects) return fail(objects.error());
    pack->objects = objects->to_vector();
  }
  limner::capi::load_views(*pack);
  *out = pack.release();
  return LIMNER_OK;
}

}  // namespace

namespace limner::capi {

limner_status open_pack_file(const char* path, limner_pack** out) {
  auto opened = limner::fingerprint_pack(path);  // first: a change from here on is refused at save
  if (!opened) return fail(opened.error());
  return finish_open(limner::PackReader::open(path, kOpenOptions), out, *opened);
}

}  // namespace limner::capi

namespace {

// limner_status mirrors limner::Errc value by value: fail(const Error&) and limner_status_string
// convert by number.
#define LIMNER_SAME_CODE(status, errc) static_assert(int(status) == int(limner::Errc::errc), #status " != Errc::" #errc)
LIMNER_SAME_CODE(LIMNER_OK, ok);
LIMNER_SAME_CODE(LIMNER_ERROR_IO, io_error);
LIMNER_SAME_CODE(LIMNER_ERROR_NOT_A_PACK, not_a_pack);
LIMNER_SAME_CODE(LIMNER_ERROR_TRUNCATED, truncated);
LIMNER_SAME_CODE(LIMNER_ERROR_CORRUPT, corrupt);
LIMNER_SAME_CODE(LIMNER_ERROR_CHECKSUM, checksum_mismatch);
LIMNER_SAME_CODE(LIMNER_ERROR_UNSUPPORTED_VERSION, unsupported_version);
LIMNER_SAME_CODE(LIMNER_ERROR_UNSUPPORTED_FEATURE, unsupported_feature);
LIMNER_SAME_CODE(LIMNER_ERROR_OUT_OF_MEMORY, out_of_memory);
LIMNER_SAME_CODE(LIMNER_ERROR_INVALID_ARGUMENT, invalid_argument);
LIMNER_SAME_CODE(LIMNER_ERROR_NOT_FOUND, not_found);
LIMNER_SAME_CODE(LIMNER_ERROR_BAD_INPUT, bad_input);
LIMNER_SAME_CODE(LIMNER_ERROR_GL, gl_error);
LIMNER_SAME_CODE(LIMNER_ERROR_CANCELLED, cancelled);
#undef LIMNER_SAME_CODE

bool finite3(const float* v) { return v && std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

#define LIMNER_NEED(cond, msg) \
  if (!(cond)) return fail(LIMNER_ERROR_INVALID_ARGUMENT, msg)

}  // namespace

extern "C" {

const char* limner_version(void) { return LIMNER_VERSION_STRING; }

uint32_t limner_version_number(void) { return LIMNER_VERSION_NUMBER; }

const char* limner_status_string(limner_status status) { return limner::errc_name(limner::Errc(int(status))); }

const char* limner_last_error(void) { return limner::capi::g_last_error.c_str(); }

limner_status limner_pack_open(const char* path, limner_pack** out) {
  LIMNER_NEED(path && out, "limner_pack_open: NULL argument");
  *out = nullptr;
  return guarded("limner_pack_open", [&] { return limner::capi::open_pack_file(path, out); });
}

limner_status limner_pack_open_memory(const void* data, size_t size, limner_pack** out) {
  LIMNER_NEED(data && out, "limner_pack_open_memory: NULL argument");
  *out = nullptr;
  return guarded("limner_pack_open_memory", [&] {
    return finish_open(limner::PackReader::open_memory({static_cast<const std::byte*>(data), size}, kOpenOptions), out);
  });
}

void limner_pack_close(limner_pack* pack) { delete pack; }

limner_status limner_pack_volume_info(const limner_pack* pack, limner_volume_info* out) {
  LIMNER_NEED(pack && out, "limner_pack_volume_info: NULL argument");
  const auto* e = pack->reader.find(limner::pack::kKindVolume);
  if (!e) return fail(LIMNER_ERROR_NOT_FOUND, "pack has no SVOL (scalar volume) section");
  *out = limner_volume_info{};
  for (int i = 0; i < 3; ++i) {
    out->dims[i] = e->dims[i];
    out->spacing[i] = e->spacing[i];
  }
  out->value_range[0] = e->value_range[0];
  out->value_range[1] = e->value_range[1];
  out->element_type = e->element_type;
  out->has_mask = pack->reader.find(limner::pack::kKindMask) ? 1 : 0;
  return LIMNER_OK;
}

uint32_t limner_pack_object_count(const limner_pack* pack) { return pack ? uint32_t(pack->objects.size()) : 0; }

limner_status limner_pack_object_info(const limner_pack* pack, uint32_t index, limner_object_info* out) {
  LIMNER_NEED(pack && out, "limner_pack_object_info: NULL argument");
  if (index >= pack->objects.size())
    return fail(LIMNER_ERROR_NOT_FOUND, "object " + std::to_string(index) + " does not exist");
  const auto& o = pack->objects[index];
  *out = limner_object_info{};
  std::memcpy(out->name, o.name, sizeof out->name);
  out->label = o.label;
  out->flags = o.flags;
  out->value_min = o.value_min;
  out->value_max = o.value_max;
  out->atlas_set = o.atlas_set;
  out->cube_size = o.cube_size;
  out->opacity_tf = o.opacity_tf;
  return LIMNER_OK;
}

int32_t limner_pack_find_object(const limner_pack* pack, const char* name) {
  if (!pack || !name) return -1;
  for (size_t i = 0; i < pack->objects.size(); ++i)
    if (std::strcmp(pack->objects[i].name, name) == 0) return int32_t(i);
  return -1;
}

limner_status limner_renderer_create(const limner_pack* pack, const limner_renderer_options* options,
                                     limner_renderer** out) {
  LIMNER_NEED(pack && out, "limner_renderer_create: NULL argument");
  *out = nullptr;
  return guarded("limner_renderer_create", [&] {
    auto scene = limner::rt::load_scene(pack->reader);
    if (!scene) {
      const std::string where = pack->reader.path().empty() ? std::string("pack") : pack->reader.path();
      return fail(limner::Error{scene.error().code, where + ": " + scene.error().message});
    }
    const limner_renderer_options opts = options ? *options : limner_renderer_options{};
    auto impl = limner::rt::Renderer::create(std::move(scene).value(), opts);
    if (!impl) return fail(impl.error());
    auto* renderer = new limner_renderer{std::move(impl).value(), {}};
    renderer->defaults = renderer->impl->params;
    *out = renderer;
    return LIMNER_OK;
  });
}

void limner_renderer_destroy(limner_renderer* renderer) { delete renderer; }

#define LIMNER_RENDERER(r)                                                             \
  if (!(r) || !(r)->impl) return fail(LIMNER_ERROR_INVALID_ARGUMENT, "NULL renderer"); \
  auto& R = *(r)->impl

limner_status limner_set_mode(limner_renderer* r, limner_mode mode) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(mode == LIMNER_MODE_SLICE || mode == LIMNER_MODE_VOLUME, "limner_set_mode: unknown mode");
  R.view.mode = mode;
  return LIMNER_OK;
}

limner_status limner_set_camera(limner_renderer* r, const limner_camera* camera) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(camera && finite3(camera->eye) && finite3(camera->target) && finite3(camera->up) &&
                  std::isfinite(camera->fov_y_degrees),
              "limner_set_camera: camera must be finite");
  LIMNER_NEED(glm::length(glm::make_vec3(camera->eye) - glm::make_vec3(camera->target)) > 0,
              "limner_set_camera: eye and target coincide");
  R.view.camera = *camera;
  return LIMNER_OK;
}

limner_status limner_get_camera(const limner_renderer* r, limner_camera* out) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(out, "limner_get_camera: NULL argument");
  *out = R.view.camera;
  return LIMNER_OK;
}

limner_status limner_set_orbit(limner_renderer* r, float yaw, float pitch, float distance_scale) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(std::isfinite(yaw) && std::isfinite(pitch) && std::isfinite(distance_scale) && distance_scale >= 0,
              "limner_set_orbit: angles and distance must be finite");
  R.set_orbit(yaw, pitch, distance_scale);
  return LIMNER_OK;
}

limner_status limner_set_plane(limner_renderer* r, const float point[3], const float normal[3]) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(finite3(point) && finite3(normal), "limner_set_plane: point and normal must be finite");
  LIMNER_NEED(glm::length(glm::make_vec3(normal)) > 1e-9f, "limner_set_plane: zero normal");
  R.view.plane_point = glm::make_vec3(point);
  R.view.plane_normal = glm::normalize(glm::make_vec3(normal));
  return LIMNER_OK;
}

limner_status limner_set_plane_axis(limner_renderer* r, int axis, float position) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(axis >= 0 && axis <= 2 && std::isfinite(position), "limner_set_plane_axis: axis must be 0..2");
  R.set_plane_axis(axis, position);
  return LIMNER_OK;
}

limner_status limner_get_plane(const limner_renderer* r, float point[3], float normal[3]) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(point && normal, "limner_get_plane: NULL argument");
  const auto& p = R.view.plane_point;
  const auto& n = R.view.plane_normal;
  point[0] = p.x, point[1] = p.y, point[2] = p.z;
  normal[0] = n.x, normal[1] = n.y, normal[2] = n.z;
  return LIMNER_OK;
}

limner_status limner_set_slice_view(limner_renderer* r, float pan_x, float pan_y, float zoom, float rotation) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(
      std::isfinite(pan_x) && std::isfinite(pan_y) && std::isfinite(zoom) && zoom > 0 && std::isfinite(rotation),
      "limner_set_slice_view: needs finite pan and rotation, zoom > 0");
  R.view.pan_x = pan_x;
  R.view.pan_y = pan_y;
  R.view.zoom = zoom;
  R.view.rotation_degrees = rotation;
  return LIMNER_OK;
}

limner_status limner_set_sample_distance(limner_renderer* r, float voxels) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(std::isfinite(voxels) && voxels >= 0.05f && voxels <= 8.0f,
              "limner_set_sample_distance: needs 0.05..8 voxels");
  R.view.sample_distance = voxels;
  return LIMNER_OK;
}

limner_status limner_set_light(limner_renderer* r, const float direction[3], int view_relative) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(finite3(direction) && glm::length(glm::make_vec3(direction)) > 1e-9f,
              "limner_set_light: direction must be finite and non-zero");
  R.view.light = glm::make_vec3(direction);
  R.view.light_view_relative = view_relative != 0;
  return LIMNER_OK;
}

limner_status limner_set_background(limner_renderer* r, const float rgba[4]) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(rgba, "limner_set_background: NULL argument");
  for (int i = 0; i < 4; ++i) {
    LIMNER_NEED(std::isfinite(rgba[i]), "limner_set_background: colour must be finite");
    R.view.background[i] = std::fmin(std::fmax(rgba[i], 0.0f), 1.0f);
  }
  return LIMNER_OK;
}

uint32_t limner_renderer_object_count(const limner_renderer* r) {
  return r && r->impl ? uint32_t(r->impl->params.size()) : 0;
}

limner_status limner_get_object_params(const limner_renderer* r, uint32_t object, limner_object_params* out) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(out, "limner_get_object_params: NULL argument");
  if (object >= R.params.size())
    return fail(LIMNER_ERROR_NOT_FOUND, "object " + std::to_string(object) + " does not exist");
  *out = R.params[object];
  return LIMNER_OK;
}

limner_status limner_set_object_params(limner_renderer* r, uint32_t object, const limner_object_params* p) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(p, "limner_set_object_params: NULL argument");
  if (object >= R.params.size())
    return fail(LIMNER_ERROR_NOT_FOUND, "object " + std::to_string(object) + " does not exist");
  LIMNER_NEED(std::isfinite(p->opacity) && p->opacity >= 0 && std::isfinite(p->render_scale) && p->render_scale > 0 &&
                  std::isfinite(p->ambient) && std::isfinite(p->diffuse) && finite3(p->silhouette_rgb) &&
                  std::isfinite(p->silhouette_strength),
              "limner_set_object_params: needs finite values, opacity >= 0, render_scale > 0");
  R.params[object] = *p;
  R.mark_objects_dirty();
  return LIMNER_OK;
}

limner_status limner_set_opacity_table(limner_renderer* r, uint32_t table, const float* values, size_t count) {
  LIMNER_RENDERER(r);
  return guarded("limner_set_opacity_table", [&] {
    auto st = R.set_opacity_table(table, values, count);
    return st ? LIMNER_OK : fail(st.error());
  });
}

limner_status limner_get_opacity_table_shape(const limner_renderer* r, uint32_t* entries, uint32_t* bins,
                                             uint32_t* tables) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(entries && bins && tables, "limner_get_opacity_table_shape: NULL argument");
  R.opacity_shape(*entries, *bins, *tables);
  return LIMNER_OK;
}

limner_status limner_set_clip_plane(limner_renderer* r, int slot, const float point[3], const float normal[3],
                                    int enabled) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(slot >= 0 && slot < LIMNER_MAX_CLIP_PLANES, "limner_set_clip_plane: slot must be 0..3");
  auto& c = R.view.clips[size_t(slot)];
  if (!enabled) {
    c.enabled = false;
    return LIMNER_OK;
  }
  LIMNER_NEED(finite3(point) && finite3(normal) && glm::length(glm::make_vec3(normal)) > 1e-9f,
              "limner_set_clip_plane: needs a finite point and a non-zero normal");
  c = {glm::make_vec3(point), glm::normalize(glm::make_vec3(normal)), true};
  return LIMNER_OK;
}

limner_status limner_set_cutaway_ellipsoid(limner_renderer* r, const float center[3], const float radii[3],
                                           float falloff, int enabled) {
  LIMNER_RENDERER(r);
  if (!enabled) {
    R.view.ellipsoid_enabled = false;
    return LIMNER_OK;
  }
  LIMNER_NEED(finite3(center) && finite3(radii) && radii[0] > 0 && radii[1] > 0 && radii[2] > 0 &&
                  std::isfinite(falloff) && falloff >= 0,
              "limner_set_cutaway_ellipsoid: needs a finite centre, positive radii and falloff >= 0");
  R.view.ellipsoid_center = glm::make_vec3(center);
  R.view.ellipsoid_radii = glm::make_vec3(radii);
  R.view.ellipsoid_falloff = falloff;
  R.view.ellipsoid_enabled = true;
  return LIMNER_OK;
}

limner_status limner_get_mode(const limner_renderer* r, limner_mode* out) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(out, "limner_get_mode: NULL argument");
  *out = R.view.mode;
  return LIMNER_OK;
}

limner_status limner_get_slice_view(const limner_renderer* r, float* pan_x, float* pan_y, float* zoom,
                                    float* rotation) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(pan_x && pan_y && zoom && rotation, "limner_get_slice_view: NULL argument");
  *pan_x = R.view.pan_x, *pan_y = R.view.pan_y, *zoom = R.view.zoom, *rotation = R.view.rotation_degrees;
  return LIMNER_OK;
}

limner_status limner_get_sample_distance(const limner_renderer* r, float* out) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(out, "limner_get_sample_distance: NULL argument");
  *out = R.view.sample_distance;
  return LIMNER_OK;
}

limner_status limner_get_light(const limner_renderer* r, float direction[3], int* view_relative) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(direction && view_relative, "limner_get_light: NULL argument");
  for (int i = 0; i < 3; ++i) direction[i] = R.view.light[i];
  *view_relative = R.view.light_view_relative ? 1 : 0;
  return LIMNER_OK;
}

limner_status limner_get_background(const limner_renderer* r, float rgba[4]) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(rgba, "limner_get_background: NULL argument");
  for (int i = 0; i < 4; ++i) rgba[i] = R.view.background[size_t(i)];
  return LIMNER_OK;
}

limner_status limner_get_clip_plane(const limner_renderer* r, int slot, float point[3], float normal[3], int* enabled) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(point && normal && enabled, "limner_get_clip_plane: NULL argument");
  LIMNER_NEED(slot >= 0 && slot < LIMNER_MAX_CLIP_PLANES, "limner_get_clip_plane: slot must be 0..3");
  const auto& c = R.view.clips[size_t(slot)];
  for (int i = 0; i < 3; ++i) point[i] = c.point[i], normal[i] = c.normal[i];
  *enabled = c.enabled ? 1 : 0;
  return LIMNER_OK;
}

limner_status limner_get_cutaway_ellipsoid(const limner_renderer* r, float center[3], float radii[3], float* falloff,
                                           int* enabled) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(center && radii && falloff && enabled, "limner_get_cutaway_ellipsoid: NULL argument");
  for (int i = 0; i < 3; ++i) center[i] = R.view.ellipsoid_center[i], radii[i] = R.view.ellipsoid_radii[i];
  *falloff = R.view.ellipsoid_falloff;
  *enabled = R.view.ellipsoid_enabled ? 1 : 0;
  return LIMNER_OK;
}

limner_status limner_get_opacity_table(const limner_renderer* r, uint32_t table, float* out, size_t count) {
  LIMNER_RENDERER(r);
  uint32_t entries = 0, bins = 0, tables = 0;
  R.opacity_shape(entries, bins, tables);
  if (table >= tables)
    return fail(LIMNER_ERROR_NOT_FOUND, "opacity table " + std::to_string(table) + " does not exist");
  const auto values = R.opacity_table(table);
  LIMNER_NEED(out && count == values.size(), "limner_get_opacity_table: count must equal the table size");
  std::copy(values.begin(), values.end(), out);
  return LIMNER_OK;
}

limner_status limner_render(limner_renderer* r, int width, int height) {
  LIMNER_RENDERER(r);
  return guarded("limner_render", [&] {
    auto st = R.render(width, height);
    return st ? LIMNER_OK : fail(st.error());
  });
}

limner_status limner_renderer_memory(const limner_renderer* r, limner_memory_report* out) {
  LIMNER_RENDERER(r);
  LIMNER_NEED(out, "limner_renderer_memory: NULL argument");
  *out = R.memory();
  return LIMNER_OK;
}

}  // extern "C"
