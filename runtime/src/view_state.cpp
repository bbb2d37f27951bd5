// Named views between a pack and a renderer (view_state.h).
#include "view_state.h"

#include <cmath>
#include <cstring>

#include "limner/pack_views.h"

namespace limner::rt {
namespace {

views::Vec3 vec3(const float* v) { return {v[0], v[1], v[2]}; }

Status check(limner_status st) {
  if (st == LIMNER_OK) return {};
  return make_error(Errc(int(st)), limner_last_error());
}

views::ObjectOverride diff(const std::string& name, const limner_object_params& p, const limner_object_params& d) {
  views::ObjectOverride o;
  o.name = name;
  if (p.visible != d.visible) o.visible = p.visible != 0;
  if (p.cutaway != d.cutaway) o.cutaway = p.cutaway != 0;
  if (p.opacity != d.opacity) o.opacity = p.opacity;
  if (p.render_scale != d.render_scale) o.render_scale = p.render_scale;
  if (p.ambient != d.ambient) o.ambient = p.ambient;
  if (p.diffuse != d.diffuse) o.diffuse = p.diffuse;
  if (std::memcmp(p.silhouette_rgb, d.silhouette_rgb, sizeof p.silhouette_rgb) != 0)
    o.silhouette_rgb = vec3(p.silhouette_rgb);
  if (p.silhouette_strength != d.silhouette_strength) o.silhouette_strength = p.silhouette_strength;
  return o;
}

bool overrides_anything(const views::ObjectOverride& o) {
  return o.visible || o.cutaway || o.opacity || o.render_scale || o.ambient || o.diffuse || o.silhouette_rgb ||
         o.silhouette_strength;
}

}  // namespace

views::NamedView capture_view(const limner_pack* pack, const limner_renderer* r,
                              const std::vector<limner_object_params>& defaults, const std::string& name) {
  views::NamedView v;
  v.name = name;
  limner_mode mode = LIMNER_MODE_VOLUME;
  limner_get_mode(r, &mode);
  v.slice = mode == LIMNER_MODE_SLICE;
  limner_camera c{};
  limner_get_camera(r, &c);
  v.camera = views::Camera{vec3(c.eye), vec3(c.target), vec3(c.up), c.fov_y_degrees};
  float point[3], normal[3];
  limner_get_plane(r, point, normal);
  v.plane = views::Plane{vec3(point), vec3(normal)};
  views::SliceView s;
  limner_get_slice_view(r, &s.pan[0], &s.pan[1], &s.zoom, &s.rotation);
  v.slice_view = s;
  for (int slot = 0; slot < LIMNER_MAX_CLIP_PLANES; ++slot) {
    int enabled = 0;
    limner_get_clip_plane(r, slot, point, normal, &enabled);
    if (enabled) v.clip_planes.push_back(views::Plane{vec3(point), vec3(normal)});
  }
  views::Ellipsoid e;
  int enabled = 0;
  limner_get_cutaway_ellipsoid(r, point, normal, &e.falloff, &enabled);
  if (enabled) e.center = vec3(point), e.radii = vec3(normal), v.ellipsoid = e;
  for (uint32_t i = 0; i < defaults.size(); ++i) {
    limner_object_params p{};
    limner_object_info info{};
    if (limner_get_object_params(r, i, &p) != LIMNER_OK || limner_pack_object_info(pack, i, &info) != LIMNER_OK)
      continue;
    views::ObjectOverride o = diff(info.name, p, defaults[i]);
    if (overrides_anything(o)) v.objects.push_back(o);
  }
  views::Light light;
  int view_relative = 1;
  limner_get_light(r, light.direction.data(), &view_relative);
  light.view_relative = view_relative != 0;
  v.light = light;
  std::array<float, 4> bg{};
  limner_get_background(r, bg.data());
  v.background = bg;
  float sd = 0.5f;
  limner_get_sample_distance(r, &sd);
  v.sample_distance = sd;
  return v;
}

Status apply_view(const views::NamedView& v, const limner_pack* pack, limner_renderer* r,
                  const std::vector<limner_object_params>& defaults, uint32_t& missing) {
  missing = 0;
  if (Status st = check(limner_set_mode(r, v.slice ? LIMNER_MODE_SLICE : LIMNER_MODE_VOLUME)); !st) return st;
  if (Status st = check(limner_set_sample_distance(r, v.sample_distance.value_or(0.5f))); !st) return st;
  if (v.camera) {
    limner_camera c{};
    for (int i = 0; i < 3; ++i)
      c.eye[i] = v.camera->eye[size_t(i)], c.target[i] = v.camera->target[size_t(i)], c.up[i] = v.camera->up[size_t(i)];
    c.fov_y_degrees = v.camera->fov;
    if (Status st = check(limner_set_camera(r, &c)); !st) return st;
  } else {
    const views::Orbit o = v.orbit.value_or(views::Orbit{});
    if (Status st = check(limner_set_orbit(r, o.yaw, o.pitch, o.distance)); !st) return st;
  }
  if (v.plane) {
    if (Status st = check(limner_set_plane(r, v.plane->point.data(), v.plane->normal.data())); !st) return st;
  } else if (Status st = check(limner_set_plane_axis(r, 2, 0.5f)); !st) {
    return st;
  }
  const views::SliceView s = v.slice_view.value_or(views::SliceView{});
  if (Status st = check(limner_set_slice_view(r, s.pan[0], s.pan[1], s.zoom, s.rotation)); !st) return st;
  for (int slot = 0; slot < LIMNER_MAX_CLIP_PLANES; ++slot) {
    const bool on = size_t(slot) < v.clip_planes.size();
    const views::Plane p = on ? v.clip_planes[size_t(slot)] : views::Plane{};
    if (Status st = check(limner_set_clip_plane(r, slot, p.point.data(), p.normal.data(), on ? 1 : 0)); !st) return st;
  }
  const views::Ellipsoid e = v.ellipsoid.value_or(views::Ellipsoid{});
  if (Status st =
          check(limner_set_cutaway_ellipsoid(r, e.center.data(), e.radii.data(), e.falloff, v.ellipsoid ? 1 : 0));
      !st)
    return st;
  for (uint32_t i = 0; i < defaults.size(); ++i)
    if (Status st = check(limner_set_object_params(r, i, &defaults[i])); !st) return st;
  for (const auto& o : v.objects) {
    const int32_t i = limner_pack_find_object(pack, o.name.c_str());
    if (i < 0) {
      ++missing;
      continue;
    }
    limner_object_params p{};
    if (Status st = check(limner_get_object_params(r, uint32_t(i), &p)); !st) return st;
    if (o.visible) p.visible = *o.visible ? 1 : 0;
    if (o.cutaway) p.cutaway = *o.cutaway ? 1 : 0;
    if (o.opacity) p.opacity = *o.opacity;
    if (o.render_scale) p.render_scale = *o.render_scale;
    if (o.ambient) p.ambient = *o.ambient;
    if (o.diffuse) p.diffuse = *o.diffuse;
    if (o.silhouette_rgb) std::memcpy(p.silhouette_rgb, o.silhouette_rgb->data(), sizeof p.silhouette_rgb);
    if (o.silhouette_strength) p.silhouette_strength = *o.silhouette_strength;
    if (Status st = check(limner_set_object_params(r, uint32_t(i), &p)); !st) return st;
  }
  const views::Light light = v.light.value_or(views::Light{});
  if (Status st = check(limner_set_light(r, light.direction.data(), light.view_relative ? 1 : 0)); !st) return st;
  const std::array<float, 4> bg = v.background.value_or(std::array<float, 4>{0, 0, 0, 1});
  return check(limner_set_background(r, bg.data()));
}

void orbit_of_camera(const limner_pack* pack, const limner_camera& c, float& yaw, float& pitch, float& distance) {
  limner_volume_info vi{};
  limner_pack_volume_info(pack, &vi);
  float d[3], len2 = 0, radius2 = 0;
  for (int i = 0; i < 3; ++i) {
    const float extent = float(vi.dims[i]) * vi.spacing[i];
    d[i] = c.eye[i] - 0.5f * extent;
    len2 += d[i] * d[i];
    radius2 += 0.25f * extent * extent;
  }
  const float len = std::sqrt(len2), fov = c.fov_y_degrees > 0 ? c.fov_y_degrees : 30.0f;
  constexpr float kDeg = 180.0f / 3.14159265f;
  yaw = std::atan2(d[1], d[0]) * kDeg;
  pitch = len > 0 ? std::asin(d[2] / len) * kDeg : 0;
  const float frame = std::sqrt(radius2) / std::sin(fov * 0.5f / kDeg) * 1.02f;
  distance = frame > 0 && len > 0 ? len / frame : 1;
}

Status save_views(const PackReader& reader, const PackFingerprint& opened, const views::ViewSet& set) {
  const std::string json = views::to_json(set);
  SectionChange c;
  c.kind = pack::kKindViews;
  c.shape = views::view_section_shape();
  c.bytes.resize(json.size());
  std::memcpy(c.bytes.data(), json.data(), json.size());
  c.codec = pack::kCodecZstd;
  return rewrite_pack(reader, opened, std::span(&c, 1));
}

namespace {

SectionShape shape_of(const pack::SectionEntry& e) {
  SectionShape s;
  s.element_type = e.element_type, s.channels = e.channels, s.rank = e.rank;
  std::memcpy(s.dims, e.dims, sizeof s.dims);
  std::memcpy(s.spacing, e.spacing, sizeof s.spacing);
  std::memcpy(s.value_range, e.value_range, sizeof s.value_range);
  std::memcpy(s.params, e.params, sizeof s.params);
  return s;
}

// OBJS with every record's visibility, opacity, render scale, lighting and silhouette from the
// renderer (the rest of each record, and any bytes a newer minor appends, kept).
Result<SectionChange> objects_change(const PackReader& reader, const limner_renderer* r) {
  auto table = read_objects(reader);
  if (!table) return std::move(table).error();
  const pack::SectionEntry& e = table->entry();
  auto data = reader.read(e);
  if (!data) return std::move(data).error();
  SectionChange c{e.kind,
                  e.id,
                  shape_of(e),
                  std::vector<std::byte>(data->bytes().begin(), data->bytes().end()),
                  pack::Codec(e.codec),
                  false};
  for (uint32_t i = 0; i < table->count(); ++i) {
    limner_object_params p{};
    if (limner_get_object_params(r, i, &p) != LIMNER_OK) return make_error(Errc::invalid_argument, limner_last_error());
    pack::ObjectParams o = (*table)[i];
    o.flags = p.visible ? (o.flags | pack::kObjectVisible) : (o.flags & ~uint32_t(pack::kObjectVisible));
    o.opacity = p.opacity, o.render_scale = p.render_scale, o.ambient = p.ambient, o.diffuse = p.diffuse;
    std::memcpy(o.silhouette_rgb, p.silhouette_rgb, sizeof o.silhouette_rgb);
    o.silhouette_strength = p.silhouette_strength;
    std::memcpy(c.bytes.data() + size_t(i) * table->record_size(), &o, sizeof o);
  }
  return c;
}

Result<SectionChange> opacity_change(const PackReader& reader, const limner_renderer* r) {
  auto view = read_opacity(reader);
  if (!view) return std::move(view).error();
  const pack::SectionEntry& e = view->entry;
  SectionChange c{e.kind, e.id, shape_of(e), std::vector<std::byte>(e.raw_size), pack::Codec(e.codec), false};
  const size_t per_table = size_t(view->entries) * view->gradient_bins;
  std::vector<float> values(per_table * view->tables);
  for (uint32_t t = 0; t < view->tables; ++t)
    if (limner_get_opacity_table(r, t, values.data() + per_table * t, per_table) != LIMNER_OK)
      return make_error(Errc::invalid_argument, limner_last_error());
  if (values.size() * sizeof(float) != c.bytes.size())
    return make_error(Errc::corrupt, "OTFN: size does not match its tables");
  std::memcpy(c.bytes.data(), values.data(), c.bytes.size());
  return c;
}

}  // namespace

Status save_look(const PackReader& reader, const PackFingerprint& opened, const limner_renderer* r) {
  std::vector<SectionChange> changes;
  if (reader.find(pack::kKindObjects)) {
    auto c = objects_change(reader, r);
    if (!c) return std::move(c).error();
    changes.push_back(std::move(*c));
  }
  if (reader.find(pack::kKindOpacity)) {
    auto c = opacity_change(reader, r);
    if (!c) return std::move(c).error();
    changes.push_back(std::move(*c));
  }
  return rewrite_pack(reader, opened, changes);
}

}  // namespace limner::rt
