// Cube packs: one cube set (ATLS), its tiling (TILE), one object (OBJS) and META JSON.
#include <nlohmann/json.hpp>

#include <cstring>
#include <string>

#include "cubes/text.h"
#include "limner/cubes.h"
#include "limner/pack.h"
#include "limner/pack_views.h"

namespace limner {
namespace {

std::span<const std::byte> as_bytes_of(const void* p, size_t n) { return {static_cast<const std::byte*>(p), n}; }

}  // namespace

Status write_cube_pack(const std::string& path, const CubeSet& set, const Tiling& tiling, std::string_view object_name,
                       float render_scale, const std::string& meta_json) {
  if (Status st = validate_tiling(tiling); !st) return st;
  if (tiling.colours != uint32_t(set.colours))
    return make_error(Errc::invalid_argument, "cube pack: tiling and cube set have different colour counts");
  const CubeSet* sets[] = {&set};
  const int gutter = 1, slot = set.cube_size + 2 * gutter;
  auto atlas = pack_atlas_rgba8(sets, slot, gutter);
  if (!atlas) return std::move(atlas).error();

  nlohmann::json meta;
  try {
    meta = meta_json.empty() ? nlohmann::json::object() : nlohmann::json::parse(meta_json);
  } catch (const std::exception& e) {
    return make_error(Errc::invalid_argument, text::cat("cube pack: META is not JSON: ", e.what()));
  }
  if (!meta.is_object()) return make_error(Errc::invalid_argument, "cube pack: META must be a JSON object");
  meta["cube_set"] = {{"channels", set.channels},   {"cube_size", set.cube_size}, {"colours", set.colours},
                      {"value_min", set.value_min}, {"value_max", set.value_max}, {"render_scale", render_scale}};

  PackWriter writer;
  const uint32_t k = uint32_t(set.colours), S = uint32_t(slot);
  SectionShape as;
  as.element_type = pack::kElemU8;
  as.channels = 4;
  as.rank = 3;
  const auto dims = atlas_dims(1, slot, set.colours);
  for (int a = 0; a < 3; ++a) as.dims[a] = dims[size_t(a)];
  as.params[pack::kAtlasSlotSize] = S;
  as.params[pack::kAtlasSetCount] = 1;
  as.params[pack::kAtlasColours] = k;
  as.params[pack::kAtlasLayersPerSet] = pack::atlas_layers(k);
  as.params[pack::kAtlasGutter] = uint32_t(gutter);
  as.value_range[0] = 0.0f;
  as.value_range[1] = 1.0f;
  if (Status st = writer.add(pack::kKindAtlas, 0, as, as_bytes_of(atlas->data(), atlas->size()), pack::kCodecZstd); !st)
    return st;

  SectionShape ts;
  const bool narrow = pack::cube_count(k) <= 256;
  ts.element_type = narrow ? pack::kElemU8 : pack::kElemU16;
  ts.channels = 1;
  ts.rank = 3;
  for (int a = 0; a < 3; ++a) ts.dims[a] = tiling.dims[size_t(a)];
  ts.params[pack::kTilingColours] = k;
  ts.params[pack::kTilingSeed] = uint32_t(tiling.seed);
  ts.value_range[1] = float(pack::cube_count(k) - 1);
  Status st_tile;
  if (narrow) {
    std::vector<uint8_t> cells(tiling.cells.begin(), tiling.cells.end());
    st_tile = writer.add(pack::kKindTiling, 0, ts, as_bytes_of(cells.data(), cells.size()), pack::kCodecZstd);
  } else {
    st_tile = writer.add(pack::kKindTiling, 0, ts, as_bytes_of(tiling.cells.data(), tiling.cells.size() * 2),
                         pack::kCodecZstd);
  }
  if (!st_tile) return st_tile;

  pack::ObjectParams obj{};
  obj.label = 1;
  obj.flags = pack::kObjectVisible | pack::kObjectHasCubes;
  std::memcpy(obj.name, object_name.data(), std::min(object_name.size(), sizeof(obj.name) - 1));
  obj.render_scale = render_scale;
  obj.ambient = 0.3f;
  obj.diffuse = 0.7f;
  obj.opacity = 1.0f;
  obj.atlas_set = 0;
  obj.cube_size = uint32_t(set.cube_size);
  obj.texture_source = 0;
  const std::string settings = meta.contains("settings") ? meta["settings"].dump() : std::string();
  obj.input_hash = settings.empty() ? 0 : xxhash64(settings.data(), settings.size());
  SectionShape os;
  os.element_type = pack::kElemStruct;
  os.rank = 1;
  os.dims[0] = 1;
  if (Status st = writer.add(pack::kKindObjects, 0, os, as_bytes_of(&obj, sizeof obj)); !st) return st;
  if (Status st = writer.add_json(pack::kKindMeta, 0, meta.dump(2)); !st) return st;
  return writer.write_file(path);
}

Result<CubePack> read_cube_pack(const std::string& path) {
  auto reader = PackReader::open(path);
  if (!reader) return std::move(reader).error();
  auto bad = [&](const std::string& what) { return make_error(Errc::bad_input, text::cat(path, ": ", what)); };
  auto named = [&](const Error& e) { return make_error(e.code, text::cat(path, ": ", e.message)); };
  if (!reader->find(pack::kKindAtlas) || !reader->find(pack::kKindTiling) || !reader->find(pack::kKindObjects))
    return bad("not a cube pack (needs ATLS, TILE and OBJS sections)");
  // The format's views check the sections (SPEC.md): record stride, atlas params, tiling faces.
  auto objects = read_objects(*reader);
  if (!objects) return named(objects.error());
  CubePack out;
  bool found = false;
  for (uint32_t i = 0; i < objects->count() && !found; ++i) {
    out.object = (*objects)[i];
    found = (out.object.flags & pack::kObjectHasCubes) != 0;
  }
  if (!found) return bad("no object with cubes in OBJS");
  auto atlas = read_atlas(*reader, &*objects);
  if (!atlas) return named(atlas.error());
  const int S = int(atlas->slot_size), k = int(atlas->colours);
  if (k < 2 || k > 4) return bad(text::cat("ATLS colours per axis ", k, " (supported: 2 to 4)"));
  auto set = unpack_atlas_set(atlas->texels(), atlas->dims, S, k, int(out.object.atlas_set), int(out.object.cube_size),
                              int(atlas->gutter));
  if (!set) return bad(set.error().message);
  out.set = std::move(*set);

  auto tiling = read_tiling(*reader, &*atlas);
  if (!tiling) return named(tiling.error());
  out.tiling.dims = tiling->dims;
  out.tiling.colours = tiling->colours;
  out.tiling.seed = tiling->seed;
  out.tiling.cells.resize(tiling->cell_count());
  for (size_t i = 0; i < out.tiling.cells.size(); ++i) out.tiling.cells[i] = uint16_t(tiling->cube(i));

  if (const pack::SectionEntry* meta = reader->find(pack::kKindMeta)) {
    auto meta_data = reader->read(*meta, true);
    if (!meta_data) return std::move(meta_data).error();
    out.meta_json.assign(reinterpret_cast<const char*>(meta_data->data()), meta_data->size());
    try {
      const auto j = nlohmann::json::parse(out.meta_json);
      if (j.contains("cube_set") && j["cube_set"].value("channels", 3) == 1) {
        // Scalar set: grey back to the sample's value range.
        const float lo = j["cube_set"].value("value_min", 0.0f), hi = j["cube_set"].value("value_max", 1.0f);
        CubeSet scalar = out.set;
        scalar.channels = 1;
        scalar.value_min = lo;
        scalar.value_max = hi;
        scalar.texels.resize(out.set.texels.size() / 3);
        const float span = hi > lo ? hi - lo : 1.0f;
        for (size_t i = 0; i < scalar.texels.size(); ++i) scalar.texels[i] = lo + out.set.texels[i * 3] * span;
        out.set = std::move(scalar);
      }
    } catch (const std::exception& e) {
      return bad(text::cat("META is not JSON: ", e.what()));
    }
  }
  return out;
}

}  // namespace limner
