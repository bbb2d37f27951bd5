// validate(): payload rules of the known section kinds and the rules that tie sections together.
#include <cmath>
#include <cstring>

#include "pack_internal.h"

namespace limner::detail {

namespace {

bool is_utf8(std::span<const std::byte> s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<uint8_t>(s[i]);
    size_t extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : 9;
    if (extra == 9 || extra > s.size() - i - 1) return false;
    for (size_t k = 1; k <= extra; ++k)
      if ((static_cast<uint8_t>(s[i + k]) >> 6) != 0x2) return false;
    i += extra + 1;
  }
  return true;
}

template <class T>
T load(std::span<const std::byte> data, size_t index) {
  T v;
  std::memcpy(&v, data.data() + index * sizeof(T), sizeof(T));
  return v;
}

template <class T>
std::optional<std::string> check_range(std::span<const std::byte> data, float lo, float hi) {
  const size_t n = data.size() / sizeof(T);
  for (size_t i = 0; i < n; ++i) {
    const auto v = static_cast<double>(load<T>(data, i));
    if (!(v >= lo && v <= hi))
      return "value " + std::to_string(v) + " of element " + std::to_string(i) + " lies outside value_range [" +
             std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
  return std::nullopt;
}

pack::ObjectParams object_at(std::span<const std::byte> objects, size_t record_size, size_t i) {
  pack::ObjectParams o;
  std::memcpy(&o, objects.data() + i * record_size, sizeof(o));  // a newer minor's extra bytes are skipped
  return o;
}

const pack::SectionEntry* first(std::span<const pack::SectionEntry> entries, uint32_t kind) {
  for (const auto& e : entries)
    if (e.kind == kind && e.id == 0) return &e;
  return nullptr;
}

}  // namespace

std::optional<std::string> check_payload(const pack::SectionEntry& e, std::span<const std::byte> data) {
  switch (e.kind) {
    case pack::kKindMeta:
      if (!is_utf8(data)) return std::string("META is not valid UTF-8");
      return std::nullopt;
    case pack::kKindVolume:
      if (e.element_type == pack::kElemU8) return check_range<uint8_t>(data, e.value_range[0], e.value_range[1]);
      if (e.element_type == pack::kElemU16) return check_range<uint16_t>(data, e.value_range[0], e.value_range[1]);
      return check_range<float>(data, e.value_range[0], e.value_range[1]);
    case pack::kKindTiling: {
      const uint32_t cubes = pack::cube_count(e.params[pack::kTilingColours]);
      const bool wide = e.element_type == pack::kElemU16;
      const size_t n = data.size() / (wide ? 2 : 1);
      for (size_t i = 0; i < n; ++i) {
        const uint32_t v = wide ? load<uint16_t>(data, i) : load<uint8_t>(data, i);
        if (v >= cubes)
          return "cell " + std::to_string(i) + " holds cube " + std::to_string(v) + " of a " + std::to_string(cubes) +
                 "-cube set";
      }
      return std::nullopt;
    }
    case pack::kKindObjects: {
      if (e.dims[0] == 0) return std::nullopt;
      const size_t record = data.size() / e.dims[0];
      for (size_t i = 0; i < e.dims[0]; ++i) {
        const pack::ObjectParams o = object_at(data, record, i);
        const std::string at = "object " + std::to_string(i) + " (byte " + std::to_string(i * record) + " of the payload)";
        if (std::memchr(o.name, 0, sizeof(o.name)) == nullptr) return at + ": name is not NUL-terminated";
        if ((o.flags & pack::kObjectHasCubes) && !(std::isfinite(o.render_scale) && o.render_scale > 0 && o.cube_size > 0))
          return at + ": has cubes but render_scale or cube_size is not positive";
        for (size_t j = 0; j < i; ++j)
          if (o.label != 0 && object_at(data, record, j).label == o.label)
            return at + ": label " + std::to_string(o.label) + " is also object " + std::to_string(j) + "'s";
      }
      return std::nullopt;
    }
    case pack::kKindOpacity: {
      const size_t n = data.size() / sizeof(float);
      for (size_t i = 0; i < n; ++i) {
        const float v = load<float>(data, i);
        if (!(v >= 0.0f && v <= 1.0f)) return "opacity entry " + std::to_string(i) + " is " + std::to_string(v) + ", not in [0, 1]";
      }
      return std::nullopt;
    }
    case pack::kKindBoundary: return check_boundary_payload(e, data);
    default: return std::nullopt;
  }
}

std::optional<std::string> check_across_sections(std::span<const pack::SectionEntry> entries,
                                                 std::span<const std::byte> objects) {
  const pack::SectionEntry* volume = first(entries, pack::kKindVolume);
  const pack::SectionEntry* mask = first(entries, pack::kKindMask);
  const pack::SectionEntry* tiling = first(entries, pack::kKindTiling);
  const pack::SectionEntry* atlas = first(entries, pack::kKindAtlas);
  const pack::SectionEntry* objs = first(entries, pack::kKindObjects);
  const pack::SectionEntry* otfn = first(entries, pack::kKindOpacity);
  if (volume && mask)
    for (int i = 0; i < 3; ++i)
      if (volume->dims[i] != mask->dims[i]) return std::string("MASK dims differ from SVOL dims");
  if (tiling && atlas && tiling->params[pack::kTilingColours] != atlas->params[pack::kAtlasColours])
    return std::string("TILE and ATLS disagree on the colours per axis (params[2])");
  if (auto why = check_boundary_across(entries, objs ? objs->dims[0] : 0)) return why;
  if (!objs || objs->dims[0] == 0) return std::nullopt;
  const size_t record = objects.size() / objs->dims[0];
  for (size_t i = 0; i < objs->dims[0]; ++i) {
    const pack::ObjectParams o = object_at(objects, record, i);
    const std::string at = "OBJS object " + std::to_string(i) + " (byte " + std::to_string(i * record) + " of the payload)";
    if (o.flags & pack::kObjectHasCubes) {
      if (!atlas) return at + ": has cubes but the pack has no ATLS section";
      if (o.atlas_set >= atlas->params[pack::kAtlasSetCount])
        return at + ": atlas_set " + std::to_string(o.atlas_set) + " but the atlas holds " +
               std::to_string(atlas->params[pack::kAtlasSetCount]) + " sets";
      const uint64_t gutter = atlas->params[pack::kAtlasGutter];
      if (uint64_t(o.cube_size) + 2 * gutter > atlas->params[pack::kAtlasSlotSize])
        return at + ": cube_size " + std::to_string(o.cube_size) + (gutter ? " with its gutter" : "") +
               " exceeds the atlas slot size " + std::to_string(atlas->params[pack::kAtlasSlotSize]);
    }
    if (otfn && o.opacity_tf >= otfn->dims[otfn->rank - 1])
      return at + ": opacity_tf " + std::to_string(o.opacity_tf) + " but OTFN holds " +
             std::to_string(otfn->dims[otfn->rank - 1]) + " tables";
  }
  return std::nullopt;
}

}  // namespace limner::detail
