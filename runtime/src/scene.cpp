// Loads and validates the sections of a pack into a Scene (see scene.h).
#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>

#include "limner/pack_views.h"

namespace limner::rt {
namespace {

Error section_error(Errc code, uint32_t kind, const std::string& what) {
  return make_error(code, fourcc_string(kind) + " section: " + what);
}

Result<SectionData> read_checked(const PackReader& reader, const pack::SectionEntry& entry) {
  auto data = reader.read(entry, /*verify_checksum=*/true);
  if (!data) return Error{data.error().code, fourcc_string(entry.kind) + " section: " + data.error().message};
  if (data->size() != entry.raw_size)
    return section_error(Errc::corrupt, entry.kind, "decoded size differs from raw_size");
  return data;
}

Status load_volume(const PackReader& reader, Scene& s) {
  auto v = read_volume(reader);
  if (!v) return v.error();
  const uint64_t n = v->voxel_count();
  s.dims = v->dims;
  s.spacing = v->spacing;
  s.element_type = v->element_type;
  float lo = v->value_min, hi = v->value_max;
  if (hi == lo) hi = lo + 1;
  s.value_min = lo;
  s.value_max = hi;
  const double scale = 65535.0 / (double(hi) - lo);
  s.volume_norm.resize(n);
  auto norm = [&](double x) {
    const double q = (x - lo) * scale + 0.5;
    return uint16_t(std::clamp(q, 0.0, 65535.0));
  };
  if (v->element_type == pack::kElemU8) {
    const auto src = v->values<uint8_t>();
    s.volume_u8.assign(src.begin(), src.end());
    for (uint64_t i = 0; i < n; ++i) s.volume_norm[i] = norm(src[i]);
  } else if (v->element_type == pack::kElemU16) {
    const auto src = v->values<uint16_t>();
    for (uint64_t i = 0; i < n; ++i) s.volume_norm[i] = norm(src[i]);
  } else {
    const auto src = v->values<float>();
    for (uint64_t i = 0; i < n; ++i) s.volume_norm[i] = std::isfinite(src[i]) ? norm(src[i]) : 0;
  }
  return {};
}

Status load_objects(const PackReader& reader, Scene& s) {
  const auto* e = reader.find(pack::kKindObjects);
  if (!e) {  // a bare volume: one grey object over the whole value range, shaped by the opacity ramp
    pack::ObjectParams o{};
    o.flags = pack::kObjectVisible | pack::kObjectByValueRange;
    std::strncpy(o.name, "volume", sizeof o.name - 1);
    o.value_min = s.value_min;
    o.value_max = s.value_max;
    o.render_scale = 1;
    o.ambient = 0.3f;
    o.diffuse = 0.7f;
    o.opacity = 1;
    s.objects = {o};
    return {};
  }
  auto table = read_objects(reader);  // count, record stride, labels, finite fields
  if (!table) return table.error();
  s.objects = table->to_vector();
  for (auto& o : s.objects) {
    auto fix = [](float& v, float lo, float hi, float fallback) {
      v = std::isfinite(v) ? std::clamp(v, lo, hi) : fallback;
    };
    fix(o.render_scale, 1.0f / 64, 4096.0f, 1.0f);
    if (o.render_scale <= 0) o.render_scale = 1;
    fix(o.ambient, 0, 16, 0.3f);
    fix(o.diffuse, 0, 16, 0.7f);
    fix(o.opacity, 0, 1024, 1.0f);
    for (float& c : o.silhouette_rgb) fix(c, 0, 1, 0);
    fix(o.silhouette_strength, 0, 1, 0);
  }
  return {};
}

Status load_atlas_and_tiling(const PackReader& reader, Scene& s) {
  bool any_cubes = false;
  for (const auto& o : s.objects) any_cubes |= (o.flags & pack::kObjectHasCubes) != 0;
  if (!any_cubes) return {};
  if (!reader.find(pack::kKindAtlas) || !reader.find(pack::kKindTiling))
    return make_error(Errc::not_found, "objects use cubes but the pack lacks an ATLS or TILE section");
  auto objects = read_objects(reader, ViewOptions{.verify_checksum = false});  // verified by load_objects
  if (!objects) return objects.error();
  auto a = read_atlas(reader, &*objects);  // params, dims, every object's set and cube size
  if (!a) return a.error();
  s.atlas.assign(a->texels().begin(), a->texels().end());
  s.atlas_dims = a->dims;
  s.slot_size = a->slot_size;
  s.atlas_gutter = a->gutter;
  s.set_count = a->set_count;
  s.colours = a->colours;
  s.layers_per_set = a->layers_per_set;
  auto t = read_tiling(reader, &*a);  // cube indices < k^4, neighbouring faces match
  if (!t) return t.error();
  s.tiling_dims = t->dims;
  s.tiling.resize(t->cell_count());
  for (size_t i = 0; i < s.tiling.size(); ++i) s.tiling[i] = uint16_t(t->cube(i));
  return {};
}

Status load_opacity(const PackReader& reader, Scene& s) {
  const auto* e = reader.find(pack::kKindOpacity);
  if (!e) {  // no tables: one linear ramp for every object
    s.tf_entries = 256;
    s.tf_gradient_bins = 1;
    s.tf_tables = 1;
    s.tf.resize(256);
    for (int i = 0; i < 256; ++i) s.tf[i] = float(i) / 255.0f;
    for (auto& o : s.objects) o.opacity_tf = 0;
    return {};
  }
  auto objects = read_objects(reader, ViewOptions{.verify_checksum = false});  // verified by load_objects
  if (!objects) return objects.error();
  auto v = read_opacity(reader, &*objects);  // shape limits, values in [0, 1], every opacity_tf < T
  if (!v) return v.error();
  s.tf_entries = v->entries;
  s.tf_gradient_bins = v->gradient_bins;
  s.tf_tables = v->tables;
  s.tf.assign(v->values().begin(), v->values().end());
  return {};
}

Status load_mask(const PackReader& reader, Scene& s) {
  const auto* e = reader.find(pack::kKindMask);
  if (!e) return {};
  auto data = read_checked(reader, *e);
  if (!data) return data.error();
  std::vector<std::pair<uint32_t, uint8_t>> lut;
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (!(s.objects[i].flags & pack::kObjectByValueRange)) lut.emplace_back(s.objects[i].label, uint8_t(i + 1));
  auto st = densify_mask(static_cast<const std::byte*>(data->data()), data->size(), s.dims, lut, s.labels);
  if (!st) return Error{st.error().code, "MASK section: " + st.error().message};
  return {};
}

// The boundary field is uploaded as stored; its object channel must agree with the mask.
Status load_boundary(const PackReader& reader, Scene& s) {
  const auto* e = reader.find(pack::kKindBoundary);
  if (!e) return {};
  if (s.labels.empty()) return section_error(Errc::corrupt, e->kind, "present but the pack has no MASK section");
  VolumeView volume;  // read_boundary checks the BNDY dims against these; SVOL is loaded already
  volume.dims = s.dims;
  ObjectTable objects;
  if (reader.find(pack::kKindObjects)) {
    auto o = read_objects(reader, ViewOptions{.verify_checksum = false});  // verified by load_objects
    if (!o) return o.error();
    objects = std::move(*o);
  }
  auto b = read_boundary(reader, volume, objects);  // dims, object bytes <= value_range max <= count, margins 1..127
  if (!b) return b.error();
  const auto texels = b->texels();
  for (size_t i = 0; i < s.voxel_count(); ++i)
    if (texels[i].object != s.labels[i])
      return section_error(Errc::corrupt, e->kind,
                           "voxel " + std::to_string(i) + " (byte " + std::to_string(2 * i) + "): object " +
                               std::to_string(texels[i].object) + ", but MASK says object " + std::to_string(s.labels[i]));
  const auto* bytes = reinterpret_cast<const uint8_t*>(texels.data());
  s.boundary.assign(bytes, bytes + 2 * s.voxel_count());
  return {};
}

}  // namespace

void build_value_lut(Scene& s, const std::vector<bool>* visible) {
  s.value_lut.assign(kValueLutSize, 0);
  s.has_value_objects = false;
  for (const auto& o : s.objects) s.has_value_objects |= (o.flags & pack::kObjectByValueRange) != 0;
  const double range = double(s.value_max) - s.value_min;
  for (uint32_t n = 0; n < kValueLutSize; ++n) {
    const double v = s.value_min + (n + 0.5) / kValueLutSize * range;
    for (size_t i = 0; i < s.objects.size(); ++i) {
      const auto& o = s.objects[i];
      const bool shown = visible ? bool((*visible)[i]) : (o.flags & pack::kObjectVisible) != 0;
      if (shown && (o.flags & pack::kObjectByValueRange) && v >= o.value_min && v <= o.value_max) {
        s.value_lut[n] = uint8_t(i + 1);
        break;
      }
    }
  }
}

Result<Scene> load_scene(const PackReader& reader) {
  Scene s;
  for (auto step : {load_volume, load_objects, load_atlas_and_tiling, load_opacity, load_mask, load_boundary}) {
    auto st = step(reader, s);
    if (!st) return st.error();
  }
  build_value_lut(s, nullptr);
  return s;
}

}  // namespace limner::rt
