// Loads and validates the sections of a pack into a Scene (see scene.h).
#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string_view>
#include <thread>

#include "limner/pack_views.h"

namespace limner::rt {
namespace {

Error section_error(Errc code, uint32_t kind, const std::string& what) {
  return make_error(code, fourcc_string(kind) + " section: " + what);
}

Status load_volume(const PackReader& reader, Scene& s) {
  auto v = read_volume(reader, ViewOptions{.decode = false});  // the entry's shape
  if (!v) return v.error();
  s.dims = v->dims;
  s.spacing = v->spacing;
  s.element_type = v->element_type;
  float lo = v->value_min, hi = v->value_max;
  if (hi == lo) hi = lo + 1;
  s.value_min = lo;
  s.value_max = hi;
  s.value_offset = v->value_offset;
  s.gradients_derived = v->gradients_derived;
  // u8 and u16 are streamed into the texture as stored (the shader maps texels to normalised
  // values); only f32, which ES cannot filter as R32F, is read whole and normalised here.
  s.reader = &reader;
  if (v->element_type != pack::kElemF32) {
    s.volume_entry = reader.find(pack::kKindVolume);
    return {};
  }
  auto whole = read_volume(reader);
  if (!whole) return whole.error();
  StoredVolume stored{s.dims, s.spacing, whole->element_type, lo, hi, whole->bytes()};
  s.volume_norm = normalised_values(stored);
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
  s.atlas = std::move(a->data);
  s.atlas_dims = a->dims;
  s.slot_size = a->slot_size;
  s.atlas_gutter = a->gutter;
  s.set_count = a->set_count;
  s.colours = a->colours;
  s.layers_per_set = a->layers_per_set;
  auto t = read_tiling(reader, &*a);  // cube indices < k^4, neighbouring faces match
  if (!t) return t.error();
  s.tiling_dims = t->dims;
  s.tiling_oblique = t->oblique;
  s.tiling_space = t->lookup_space;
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

// A pack of format 1.0 or 1.1 lacks what the GPU takes (GRAD, BRCK, LABL); upgrade adds it.
Error needs_upgrade(const PackReader& reader, const std::string& what) {
  const std::string name = reader.path().empty() ? "OLD.limner" : reader.path();
  return make_error(Errc::unsupported_version, "pack format " + std::to_string(reader.version_major()) + "." +
                                                   std::to_string(reader.version_minor()) + " has no " + what +
                                                   " section (GPU-ready data, format 1.2); run `limner-bake upgrade " +
                                                   name + " NEW.limner` to add it without re-baking");
}

// LABL and GRAD: shape-checked (the renderer streams and checks their payloads); BRCK decoded.
Status load_gpu_sections(const PackReader& reader, Scene& s) {
  const auto count = uint32_t(s.objects.size());
  bool segmented = false;
  for (const auto& o : s.objects) segmented |= !(o.flags & pack::kObjectByValueRange);
  if (segmented || reader.find(pack::kKindMask)) {
    if (!reader.find(pack::kKindLabels)) return needs_upgrade(reader, "LABL");
    auto labels = voxel_section_entry(reader, pack::kKindLabels, 1, s.dims);
    if (!labels) return std::move(labels).error();
    s.labels_entry = *labels;
  }
  if (s.gradients_derived) {  // the renderer computes them at upload
    if (reader.find(pack::kKindGradients))
      return section_error(Errc::corrupt, pack::kKindGradients,
                           "present, but SVOL params[1] says the player derives the gradients");
  } else {
    if (!reader.find(pack::kKindGradients)) return needs_upgrade(reader, "GRAD");
    auto gradients = voxel_section_entry(reader, pack::kKindGradients, 4, s.dims);
    if (!gradients) return std::move(gradients).error();
    s.gradients_entry = *gradients;
  }
  if (!reader.find(pack::kKindBricks)) return needs_upgrade(reader, "BRCK");
  auto bricks = read_bricks(reader, s.dims, count);
  if (!bricks) return std::move(bricks).error();
  s.bricks = std::move(*bricks);
  return {};
}

// The boundary field's entry, shape-checked (read_boundary); its payload is streamed and checked,
// against LABL too, by the renderer.
Status read_boundary_field(const PackReader& reader, Scene& s) {
  if (!reader.find(pack::kKindBoundary)) return {};
  VolumeView volume;  // read_boundary checks the BNDY dims against these; SVOL is loaded already
  volume.dims = s.dims;
  ObjectTable objects;
  if (reader.find(pack::kKindObjects)) {
    auto o = read_objects(reader, ViewOptions{.verify_checksum = false});  // verified by load_objects
    if (!o) return o.error();
    objects = std::move(*o);
  }
  auto b = read_boundary(reader, volume, objects, ViewOptions{.decode = false});  // dims, value_range max <= count
  if (!b) return b.error();
  if (!reader.find(pack::kKindLabels))
    return section_error(Errc::corrupt, pack::kKindBoundary, "present but the pack has no LABL section");
  s.boundary = std::move(*b);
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
  for (auto step : {load_volume, load_objects, load_opacity}) {
    auto st = step(reader, s);
    if (!st) return st.error();
  }
  // The bricks on a second thread, the atlas and the tiling here (the per-voxel sections are
  // streamed by the renderer). Each step fills its own fields of `s`.
  Status gpu;
  std::thread worker([&] {
    try {
      gpu = load_gpu_sections(reader, s);
    } catch (const std::bad_alloc&) {  // nothing may escape a thread; the caller reports it
      gpu = make_error(Errc::out_of_memory, "out of memory decoding BRCK");
    }
  });
  Status here = load_atlas_and_tiling(reader, s);
  if (here) here = read_boundary_field(reader, s);
  worker.join();
  if (!gpu) return gpu.error();
  if (!here) return here.error();
  build_value_lut(s, nullptr);
  return s;
}

}  // namespace limner::rt
