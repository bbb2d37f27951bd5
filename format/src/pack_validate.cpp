// validate(): every section decodes, the payload rules of the known kinds hold (through the
// section views that every reader uses), and the rules across sections (SPEC.md section 8).
#include "limner/pack_views.h"
#include "pack_internal.h"

namespace limner::detail {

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

namespace {

bool has_view(uint32_t kind) {
  switch (kind) {
    case pack::kKindVolume:
    case pack::kKindObjects:
    case pack::kKindAtlas:
    case pack::kKindTiling:
    case pack::kKindOpacity:
    case pack::kKindBoundary: return true;
    default: return false;
  }
}

// Sections without a view (META, MASK, unknown kinds, ids other than 0) must still decode.
Status decode_the_rest(const PackReader& reader) {
  for (const auto& e : reader.sections()) {
    if (has_view(e.kind) && e.id == 0) continue;
    auto data = reader.read(e);
    if (!data) return std::move(data).error();
    if (e.kind == pack::kKindMeta && !is_utf8(data->bytes()))
      return make_error(Errc::corrupt, fourcc_string(e.kind) + " section (data at byte " + std::to_string(e.offset) +
                                           "): META is not valid UTF-8");
  }
  return {};
}

template <class View>
Status first_error(const Result<View>& r) {
  return r ? Status{} : Status(r.error());
}

}  // namespace

Status validate_payloads(const PackReader& reader) {
  if (Status s = decode_the_rest(reader); !s) return s;
  const ViewOptions opts{.verify_checksum = false};  // validate() verified every checksum
  std::optional<VolumeView> volume;
  if (reader.find(pack::kKindVolume)) {
    auto v = read_volume(reader, opts);
    if (!v) return std::move(v).error();
    if (Status s = check_volume_values(*v); !s) return s;
    volume = std::move(*v);
  }
  ObjectTable objects;  // count 0 without OBJS
  if (reader.find(pack::kKindObjects)) {
    auto o = read_objects(reader, opts);
    if (!o) return std::move(o).error();
    objects = std::move(*o);
  }
  std::optional<AtlasView> atlas;
  if (reader.find(pack::kKindAtlas)) {
    auto a = read_atlas(reader, &objects, opts);
    if (!a) return std::move(a).error();
    if (Status s = check_atlas_unused_texels(*a, objects); !s) return s;
    atlas = std::move(*a);
  } else if (objects.any_with_cubes()) {
    return make_error(Errc::corrupt, "OBJS has objects with cubes but the pack has no ATLS section");
  }
  if (reader.find(pack::kKindTiling))
    if (Status s = first_error(read_tiling(reader, atlas ? &*atlas : nullptr, opts)); !s) return s;
  if (reader.find(pack::kKindOpacity))
    if (Status s = first_error(read_opacity(reader, &objects, opts)); !s) return s;
  const pack::SectionEntry* mask = reader.find(pack::kKindMask);
  if (volume && mask)
    for (int i = 0; i < 3; ++i)
      if (volume->dims[size_t(i)] != mask->dims[i]) return make_error(Errc::corrupt, "MASK dims differ from SVOL dims");
  if (const pack::SectionEntry* b = reader.find(pack::kKindBoundary)) {
    if (!volume || !mask)
      return make_error(Errc::corrupt, "BNDY section (data at byte " + std::to_string(b->offset) +
                                           "): BNDY needs SVOL and MASK sections (it refines the mask's objects)");
    auto boundary = read_boundary(reader, *volume, objects, opts);
    if (!boundary) return std::move(boundary).error();
    if (Status s = check_boundary_mixed_flags(*boundary); !s) return s;
  }
  return check_gpu_sections(reader);
}

}  // namespace limner::detail
