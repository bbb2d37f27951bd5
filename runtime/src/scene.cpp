// Loads and validates the sections of a pack into a Scene (see scene.h).
#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>
#include <unordered_set>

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

// dims product with overflow checks; 0 on overflow.
uint64_t product(const uint32_t* dims, int n) {
  uint64_t p = 1;
  for (int i = 0; i < n; ++i) {
    if (dims[i] == 0) return 0;
    if (p > (uint64_t(1) << 40) / dims[i]) return 0;
    p *= dims[i];
  }
  return p;
}

Status load_volume(const PackReader& reader, Scene& s) {
  const auto* e = reader.find(pack::kKindVolume);
  if (!e) return make_error(Errc::not_found, "pack has no SVOL (scalar volume) section");
  const uint64_t n = product(e->dims, 3);
  const uint32_t es = pack::element_size(e->element_type);
  if (n == 0 || e->channels != 1 ||
      (e->element_type != pack::kElemU8 && e->element_type != pack::kElemU16 && e->element_type != pack::kElemF32))
    return section_error(Errc::corrupt, e->kind, "needs u8/u16/f32, 1 channel, non-zero dims");
  if (n > (uint64_t(1) << 31)) return section_error(Errc::corrupt, e->kind, "volume too large");
  if (e->raw_size != n * es) return section_error(Errc::corrupt, e->kind, "raw_size does not match dims x element size");
  auto data = read_checked(reader, *e);
  if (!data) return data.error();
  for (int i = 0; i < 3; ++i) {
    s.dims[i] = e->dims[i];
    const float sp = e->spacing[i];
    s.spacing[i] = (std::isfinite(sp) && sp > 0) ? sp : 1.0f;
  }
  s.element_type = e->element_type;
  float lo = e->value_range[0], hi = e->value_range[1];
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi >= lo))
    return section_error(Errc::corrupt, e->kind, "value_range is not a finite min <= max");
  if (hi == lo) hi = lo + 1;
  s.value_min = lo;
  s.value_max = hi;
  // u8 and u16 are uploaded as stored (the shader maps texels to normalised values); only f32,
  // which ES cannot filter as R32F, is normalised here.
  if (e->element_type == pack::kElemF32) {
    StoredVolume v{s.dims, s.spacing, e->element_type, lo, hi, data->bytes()};
    s.volume_norm = normalised_values(v);
  } else {
    s.volume = std::move(*data);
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
  const uint32_t count = e->dims[0];
  if (count == 0 || count > kMaxObjects)
    return section_error(Errc::corrupt, e->kind, "object count " + std::to_string(count) + " outside 1.." +
                                                     std::to_string(kMaxObjects));
  if (e->raw_size != uint64_t(count) * sizeof(pack::ObjectParams))
    return section_error(Errc::corrupt, e->kind, "raw_size is not count x 160 bytes");
  auto data = read_checked(reader, *e);
  if (!data) return data.error();
  s.objects.resize(count);
  std::memcpy(s.objects.data(), data->data(), size_t(count) * sizeof(pack::ObjectParams));
  std::unordered_set<uint32_t> labels;
  for (uint32_t i = 0; i < count; ++i) {
    auto& o = s.objects[i];
    o.name[sizeof(o.name) - 1] = '\0';
    const std::string where = "object " + std::to_string(i) + " (" + o.name + "): ";
    if (!(o.flags & pack::kObjectByValueRange)) {
      if (o.label == 0) return section_error(Errc::corrupt, e->kind, where + "label 0 is the background");
      if (!labels.insert(o.label).second)
        return section_error(Errc::corrupt, e->kind, where + "duplicate label " + std::to_string(o.label));
    }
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
    if (!std::isfinite(o.value_min) || !std::isfinite(o.value_max))
      return section_error(Errc::corrupt, e->kind, where + "value range is not finite");
  }
  return {};
}

Status load_atlas_and_tiling(const PackReader& reader, Scene& s) {
  bool any_cubes = false;
  for (const auto& o : s.objects) any_cubes |= (o.flags & pack::kObjectHasCubes) != 0;
  const auto* a = reader.find(pack::kKindAtlas);
  const auto* t = reader.find(pack::kKindTiling);
  if (!any_cubes) return {};
  if (!a || !t) return make_error(Errc::not_found, "objects use cubes but the pack lacks an ATLS or TILE section");

  // Atlas: RGBA8, 4S x 4S x (M * L * S).
  const uint32_t S = a->params[pack::kAtlasSlotSize], M = a->params[pack::kAtlasSetCount];
  const uint32_t k = a->params[pack::kAtlasColours];
  uint32_t L = a->params[pack::kAtlasLayersPerSet];
  if (S == 0 || S > 256 || M == 0 || M > 256 || k < 1 || k > 16)
    return section_error(Errc::corrupt, a->kind, "params: slot size, set count or colours out of range");
  if (L == 0) L = pack::atlas_layers(k);
  if (L < pack::atlas_layers(k)) return section_error(Errc::corrupt, a->kind, "too few layers per set for its cubes");
  if (a->element_type != pack::kElemU8 || a->channels != 4 || a->dims[0] != 4 * S || a->dims[1] != 4 * S ||
      uint64_t(a->dims[2]) != uint64_t(M) * L * S)
    return section_error(Errc::corrupt, a->kind, "dims must be 4S x 4S x (M*L*S) RGBA8");
  const uint64_t atlas_bytes = product(a->dims, 3) * 4;
  if (atlas_bytes == 0 || a->raw_size != atlas_bytes) return section_error(Errc::corrupt, a->kind, "raw_size does not match dims");
  auto ad = read_checked(reader, *a);
  if (!ad) return ad.error();
  s.atlas.assign(static_cast<const uint8_t*>(ad->data()), static_cast<const uint8_t*>(ad->data()) + atlas_bytes);
  s.atlas_dims = {a->dims[0], a->dims[1], a->dims[2]};
  s.slot_size = S;
  s.atlas_gutter = a->params[pack::kAtlasGutter];
  if (s.atlas_gutter > pack::kMaxAtlasGutter) return section_error(Errc::corrupt, a->kind, "params[4]: gutter must be 0 or 1");
  s.set_count = M;
  s.colours = k;
  s.layers_per_set = L;

  // Tiling: u8/u16 cube index per cell.
  const uint64_t cells = product(t->dims, 3);
  const uint32_t es = pack::element_size(t->element_type);
  if (cells == 0 || cells > (uint64_t(1) << 31) || t->channels != 1 ||
      (t->element_type != pack::kElemU8 && t->element_type != pack::kElemU16) || t->raw_size != cells * es)
    return section_error(Errc::corrupt, t->kind, "needs u8/u16 cube indices with raw_size = cells x element size");
  auto td = read_checked(reader, *t);
  if (!td) return td.error();
  s.tiling_dims = {t->dims[0], t->dims[1], t->dims[2]};
  s.tiling.resize(cells);
  const uint32_t cubes = pack::cube_count(k);
  const std::byte* src = static_cast<const std::byte*>(td->data());
  for (uint64_t i = 0; i < cells; ++i) {
    uint16_t v = 0;
    if (es == 1) v = uint16_t(src[i]);
    else std::memcpy(&v, src + 2 * i, 2);
    if (v >= cubes)
      return section_error(Errc::corrupt, t->kind, "cell " + std::to_string(i) + " holds cube " + std::to_string(v) +
                                                       " of a " + std::to_string(cubes) + "-cube set");
    s.tiling[i] = v;
  }

  for (size_t i = 0; i < s.objects.size(); ++i) {
    auto& o = s.objects[i];
    if (!(o.flags & pack::kObjectHasCubes)) continue;
    const std::string where = "object " + std::to_string(i) + " (" + o.name + "): ";
    if (o.atlas_set >= M) return section_error(Errc::corrupt, pack::kKindObjects, where + "atlas_set beyond the atlas");
    if (o.cube_size == 0) o.cube_size = S - 2 * s.atlas_gutter;
    if (uint64_t(o.cube_size) + 2 * s.atlas_gutter > S)
      return section_error(Errc::corrupt, pack::kKindObjects, where + "cube_size (and gutter) exceeds the atlas slot size");
  }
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
  uint32_t N = e->dims[0], G = 1, T = e->dims[1];
  if (e->rank >= 3) {
    G = e->dims[1];
    T = e->dims[2];
  }
  const uint32_t d3[3] = {N, G, T};
  const uint64_t n = product(d3, 3);
  if (e->element_type != pack::kElemF32 || e->channels != 1 || N < 2 || N > 4096 || G > 256 || T > 1024 || n == 0 ||
      e->raw_size != n * 4)
    return section_error(Errc::corrupt, e->kind, "needs f32 (entries 2..4096, [gradient bins,] tables) matching raw_size");
  auto data = read_checked(reader, *e);
  if (!data) return data.error();
  s.tf_entries = N;
  s.tf_gradient_bins = G;
  s.tf_tables = T;
  s.tf.resize(n);
  std::memcpy(s.tf.data(), data->data(), n * 4);
  for (float& v : s.tf) v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].opacity_tf >= T)
      return section_error(Errc::corrupt, pack::kKindObjects,
                           "object " + std::to_string(i) + ": opacity_tf " + std::to_string(s.objects[i].opacity_tf) +
                               " beyond the " + std::to_string(T) + " tables");
  return {};
}

// A pack of format 1.0 or 1.1 lacks what the GPU takes (GRAD, BRCK, LABL); upgrade adds it.
Error needs_upgrade(const PackReader& reader, const std::string& what) {
  const std::string name = reader.path().empty() ? "OLD.limner" : reader.path();
  return make_error(Errc::unsupported_version,
                    "pack format " + std::to_string(reader.version_major()) + "." + std::to_string(reader.version_minor()) +
                        " has no " + what + " section (GPU-ready data, format 1.2); run `limner-bake upgrade " + name +
                        " NEW.limner` to add it without re-baking");
}

// LABL, GRAD and BRCK: decompressed and shape-checked, then uploaded as they are.
Status load_gpu_sections(const PackReader& reader, Scene& s) {
  const auto count = uint32_t(s.objects.size());
  bool segmented = false;
  for (const auto& o : s.objects) segmented |= !(o.flags & pack::kObjectByValueRange);
  if (segmented || reader.find(pack::kKindMask)) {
    if (!reader.find(pack::kKindLabels)) return needs_upgrade(reader, "LABL");
    auto labels = read_labels(reader, s.dims, count);
    if (!labels) return std::move(labels).error();
    s.labels = std::move(labels->data);
  }
  if (!reader.find(pack::kKindGradients)) return needs_upgrade(reader, "GRAD");
  auto gradients = read_gradients(reader, s.dims);
  if (!gradients) return std::move(gradients).error();
  s.gradients = std::move(gradients->data);
  if (!reader.find(pack::kKindBricks)) return needs_upgrade(reader, "BRCK");
  auto bricks = read_bricks(reader, s.dims, count);
  if (!bricks) return std::move(bricks).error();
  s.bricks = std::move(*bricks);
  return {};
}

// The boundary field is uploaded as stored.
Status load_boundary(const PackReader& reader, Scene& s) {
  const auto* e = reader.find(pack::kKindBoundary);
  if (!e) return {};
  if (s.labels.size() == 0) return section_error(Errc::corrupt, e->kind, "present but the pack has no LABL section");
  if (e->element_type != pack::kElemU8 || e->channels != 2 || e->dims[0] != s.dims[0] || e->dims[1] != s.dims[1] ||
      e->dims[2] != s.dims[2] || e->raw_size != uint64_t(s.voxel_count()) * 2)
    return section_error(Errc::corrupt, e->kind, "needs u8 x 2 channels with the SVOL dims");
  auto data = read_checked(reader, *e);
  if (!data) return data.error();
  // Byte 0 must be LABL's object: a field that disagrees would draw other objects' outlines.
  const auto texels = data->as<uint8_t>();
  const auto labels = s.labels.as<uint8_t>();
  for (size_t i = 0; i < s.voxel_count(); ++i)
    if (texels[2 * i] != labels[i] || (texels[2 * i + 1] & pack::kBoundaryMarginMask) == 0)
      return section_error(Errc::corrupt, e->kind,
                           "voxel " + std::to_string(i) + " (byte " + std::to_string(2 * i) + "): object " +
                               std::to_string(texels[2 * i]) + ", margin " +
                               std::to_string(texels[2 * i + 1] & pack::kBoundaryMarginMask) + ", but LABL says object " +
                               std::to_string(labels[i]) + " (margins are 1..127)");
  s.boundary = std::move(*data);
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
  for (auto step : {load_volume, load_objects, load_atlas_and_tiling, load_opacity, load_gpu_sections, load_boundary}) {
    auto st = step(reader, s);
    if (!st) return st.error();
  }
  build_value_lut(s, nullptr);
  return s;
}

}  // namespace limner::rt
