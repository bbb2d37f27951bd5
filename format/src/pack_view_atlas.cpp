// ATLS and TILE views (SPEC.md "ATLS", "TILE").
#include <cstring>

#include "pack_views_internal.h"

namespace limner {

using detail::view_error;

namespace {

std::string param(int index, const char* name) {
  return "params[" + std::to_string(index) + "] (" + name + ", entry byte " + std::to_string(88 + 4 * index) + ")";
}

Status check_atlas_params(const pack::SectionEntry& e, uint64_t required_features) {
  const uint32_t S = e.params[pack::kAtlasSlotSize], M = e.params[pack::kAtlasSetCount];
  const uint32_t k = e.params[pack::kAtlasColours], L = e.params[pack::kAtlasLayersPerSet];
  const uint32_t G = e.params[pack::kAtlasGutter];
  if (e.element_type != pack::kElemU8 || e.channels != 4 || e.rank != 3)
    return view_error(e, "must be u8 RGBA (4 channels), rank 3");
  if (G > pack::kMaxAtlasGutter)
    return view_error(e, param(4, "gutter G") + " is " + std::to_string(G) + ", not 0 or 1");
  if (G > 0 && !(required_features & pack::kFeatureAtlasGutter))
    return view_error(e, param(4, "gutter G") + " is 1 but the header does not require the atlas-gutter feature");
  if (S < 1 + 2 * G || S > pack::kMaxAtlasSlotSize)
    return view_error(e, param(0, "slot size S") + " is " + std::to_string(S) + ", not " + std::to_string(1 + 2 * G) +
                             ".." + std::to_string(pack::kMaxAtlasSlotSize) + " (pack::kMaxAtlasSlotSize)");
  if (M < 1 || M > pack::kMaxAtlasSets)
    return view_error(
        e, param(1, "sets M") + " is " + std::to_string(M) + ", not 1.." + std::to_string(pack::kMaxAtlasSets));
  if (k < pack::kMinColours || k > pack::kMaxColours)
    return view_error(e, param(2, "colours k") + " is " + std::to_string(k) + ", not " +
                             std::to_string(pack::kMinColours) + ".." + std::to_string(pack::kMaxColours));
  if (L != pack::atlas_layers(k))
    return view_error(e, param(3, "layers L") + " is " + std::to_string(L) +
                             ", not ceil(k^4 / 16) = " + std::to_string(pack::atlas_layers(k)));
  if (e.dims[0] != 4 * S || e.dims[1] != 4 * S || uint64_t(e.dims[2]) != uint64_t(M) * L * S)
    return view_error(
        e, "dims " + detail::coords(e.dims[0], e.dims[1], e.dims[2]) +
               " (entry byte 48) are not 4S x 4S x M*L*S = " + detail::coords(4 * S, 4 * S, uint64_t(M) * L * S));
  if (e.raw_size != uint64_t(e.dims[0]) * e.dims[1] * e.dims[2] * 4)
    return view_error(e, "raw_size " + std::to_string(e.raw_size) + " is not dims x 4");
  return {};
}

Status check_object_sets(const pack::SectionEntry& atlas, const AtlasView& a, const ObjectTable& objects) {
  for (uint32_t i = 0; i < objects.count(); ++i) {
    const pack::ObjectParams o = objects[i];
    if (!(o.flags & pack::kObjectHasCubes)) continue;
    const std::string at = "OBJS object " + std::to_string(i) + " \"" + o.name + "\"";
    if (o.atlas_set >= a.set_count)
      return view_error(atlas, at + ": atlas_set " + std::to_string(o.atlas_set) + " but the atlas holds " +
                                   std::to_string(a.set_count) + " sets");
    if (uint64_t(o.cube_size) + 2 * a.gutter > a.slot_size)
      return view_error(atlas, at + ": cube_size " + std::to_string(o.cube_size) +
                                   (a.gutter ? " with its gutter" : "") + " exceeds the slot size " +
                                   std::to_string(a.slot_size));
  }
  return {};
}

}  // namespace

Result<AtlasView> read_atlas(const PackReader& reader, const ObjectTable* objects, ViewOptions options) {
  const pack::SectionEntry* e = reader.find(pack::kKindAtlas);
  if (!e) return make_error(Errc::not_found, "pack has no ATLS section");
  if (Status st = check_atlas_params(*e, reader.header().required_features); !st) return std::move(st).error();
  AtlasView a;
  a.slot_size = e->params[pack::kAtlasSlotSize];
  a.set_count = e->params[pack::kAtlasSetCount];
  a.colours = e->params[pack::kAtlasColours];
  a.layers_per_set = e->params[pack::kAtlasLayersPerSet];
  a.gutter = e->params[pack::kAtlasGutter];
  a.dims = {e->dims[0], e->dims[1], e->dims[2]};
  a.entry = *e;
  if (objects)
    if (Status st = check_object_sets(*e, a, *objects); !st) return std::move(st).error();
  auto data = detail::read_view_section(reader, pack::kKindAtlas, options, e);
  if (!data) return std::move(data).error();
  a.data = std::move(*data);
  return a;
}

Status check_atlas_unused_texels(const AtlasView& a, const ObjectTable& objects) {
  std::vector<uint32_t> cube_size(a.set_count, 0);  // 0: no object uses the set
  for (uint32_t i = 0; i < objects.count(); ++i) {
    const pack::ObjectParams o = objects[i];
    if ((o.flags & pack::kObjectHasCubes) && o.atlas_set < a.set_count && cube_size[o.atlas_set] == 0)
      cube_size[o.atlas_set] = o.cube_size;
  }
  const auto t = a.texels();
  const uint32_t S = a.slot_size, cubes = pack::cube_count(a.colours);
  for (uint32_t m = 0; m < a.set_count; ++m) {
    const uint32_t used = cube_size[m] + 2 * a.gutter;  // the cube and its gutter: [0, used) of the slot
    if (cube_size[m] == 0) continue;
    for (uint32_t c = 0; c < cubes; ++c) {
      const pack::AtlasSlot s = pack::atlas_slot(m, c, S, a.layers_per_set);
      for (uint32_t z = 0; z < S; ++z)
        for (uint32_t y = 0; y < S; ++y)
          for (uint32_t x = 0; x < S; ++x) {
            const size_t at = a.texel_index(s.x + x, s.y + y, s.z + z) * 4;
            const bool inside = x < used && y < used && z < used;
            const bool ok = inside ? t[at + 3] == 255 : (t[at] | t[at + 1] | t[at + 2] | t[at + 3]) == 0;
            if (!ok)
              return view_error(
                  a.entry,
                  "set " + std::to_string(m) + " cube " + std::to_string(c) + ": texel " +
                      detail::coords(s.x + x, s.y + y, s.z + z) + " (payload byte " + std::to_string(at) +
                      (inside ? ") inside the cube and its gutter has alpha " + std::to_string(t[at + 3]) + ", not 255"
                              : ") outside the cube and its gutter is not (0, 0, 0, 0)"));
          }
    }
  }
  return {};
}

uint32_t TilingView::cube(size_t cell) const {
  if (element_type == pack::kElemU8) return std::to_integer<uint32_t>(data.bytes()[cell]);
  uint16_t v;
  std::memcpy(&v, data.bytes().data() + 2 * cell, 2);
  return v;
}

namespace {

// The first cell whose -x, -y or -z face differs from its neighbour's opposite face.
Status check_faces(const TilingView& t) {
  const uint32_t k = t.colours;
  for (uint32_t z = 0; z < t.dims[2]; ++z)
    for (uint32_t y = 0; y < t.dims[1]; ++y)
      for (uint32_t x = 0; x < t.dims[0]; ++x) {
        const pack::CubeFaces f = pack::cube_faces(t.cube(x, y, z), k);
        const char* axis = nullptr;
        uint32_t mine = 0, theirs = 0;
        if (x > 0 && (theirs = pack::cube_faces(t.cube(x - 1, y, z), k).pos_x) != f.neg_x)
          axis = "x", mine = f.neg_x;
        else if (y > 0 && (theirs = pack::cube_faces(t.cube(x, y - 1, z), k).pos_y) != f.neg_y)
          axis = "y", mine = f.neg_y;
        else if (z > 0 && (theirs = pack::cube_faces(t.cube(x, y, z - 1), k).pos_z) != f.neg_z)
          axis = "z", mine = f.neg_z;
        if (axis)
          return view_error(t.entry, "cell " + detail::coords(x, y, z) + " (cube " + std::to_string(t.cube(x, y, z)) +
                                         "): its -" + axis + " face has colour " + std::to_string(mine) +
                                         " but the neighbour's +" + axis + " face has " + std::to_string(theirs) +
                                         " (SPEC.md TILE validity)");
      }
  return {};
}

}  // namespace

Result<TilingView> read_tiling(const PackReader& reader, const AtlasView* atlas, ViewOptions options) {
  const pack::SectionEntry* e = reader.find(pack::kKindTiling);
  if (!e) return make_error(Errc::not_found, "pack has no TILE section");
  const uint32_t k = e->params[pack::kTilingColours];
  if (k < pack::kMinColours || k > pack::kMaxColours)
    return view_error(*e, "params[2] (colours k, entry byte 96) is " + std::to_string(k) + ", not " +
                              std::to_string(pack::kMinColours) + ".." + std::to_string(pack::kMaxColours));
  const uint8_t want = pack::cube_count(k) <= 256 ? pack::kElemU8 : pack::kElemU16;
  if (e->element_type != want || e->channels != 1 || e->rank != 3)
    return view_error(*e, "with " + std::to_string(pack::cube_count(k)) +
                              " cubes the element type (entry byte 9) must be " +
                              (want == pack::kElemU8 ? "u8" : "u16") + ", 1 channel, rank 3");
  if (atlas && atlas->colours != k)
    return view_error(
        *e, "params[2] (colours k) is " + std::to_string(k) + " but ATLS has " + std::to_string(atlas->colours));
  const uint64_t cells = uint64_t(e->dims[0]) * e->dims[1] * e->dims[2];
  if (cells == 0 || cells > pack::kMaxTilingCells)
    return view_error(*e, "dims " + detail::coords(e->dims[0], e->dims[1], e->dims[2]) + " hold " +
                              std::to_string(cells) + " cells, not 1.." + std::to_string(pack::kMaxTilingCells) +
                              " (pack::kMaxTilingCells)");
  if (e->raw_size != cells * pack::element_size(want))
    return view_error(*e, "raw_size " + std::to_string(e->raw_size) + " is not cells x element size");
  auto data = detail::read_view_section(reader, pack::kKindTiling, options, e);
  if (!data) return std::move(data).error();
  TilingView t;
  t.dims = {e->dims[0], e->dims[1], e->dims[2]};
  t.colours = k;
  t.seed = e->params[pack::kTilingSeed];
  t.oblique = e->params[pack::kTilingOrientation] == pack::kTilingOblique;
  t.lookup_space = e->params[pack::kTilingSpace];
  t.element_type = want;
  t.data = std::move(*data);
  t.entry = *e;
  const uint32_t cubes = pack::cube_count(k);
  for (size_t i = 0; i < cells; ++i)
    if (const uint32_t c = t.cube(i); c >= cubes)
      return view_error(*e, "cell " + std::to_string(i) + " (payload byte " +
                                std::to_string(i * pack::element_size(want)) + ") holds cube " + std::to_string(c) +
                                " of a " + std::to_string(cubes) + "-cube set");
  if (Status st = check_faces(t); !st) return std::move(st).error();
  return t;
}

}  // namespace limner
