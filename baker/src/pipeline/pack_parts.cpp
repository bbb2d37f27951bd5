// Pack pieces of the bake: cube blocks in and out of atlases, the SVOL encoding, reading the
// cube sets of an existing pack (rebake reuse, cubes_from).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "limner/boundary_field.h"
#include "limner/pack.h"
#include "pipeline_internal.h"

namespace limner::detail {

Result<CubeBlock> cube_block_from_atlas(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot,
                                        int colours, int set, int cube_size, int gutter) {
  const uint32_t layers = pack::atlas_layers(uint32_t(colours));
  const uint32_t cubes = pack::cube_count(uint32_t(colours));
  if (cube_size < 1 || gutter < 0 || cube_size + 2 * gutter > slot || dims[0] != uint32_t(4 * slot) || dims[1] != uint32_t(4 * slot) ||
      uint64_t(set + 1) * layers * uint64_t(slot) > dims[2] ||
      atlas.size() < uint64_t(dims[0]) * dims[1] * dims[2] * 4)
    return make_error(Errc::corrupt, "atlas: set " + std::to_string(set) + " with cube size " +
                                         std::to_string(cube_size) + " does not fit the atlas");
  CubeBlock b;
  b.cube_size = cube_size;
  b.colours = colours;
  const size_t C = size_t(cube_size);
  b.rgba.resize(cubes * C * C * C * 4);
  for (uint32_t i = 0; i < cubes; ++i) {
    const pack::AtlasSlot s = pack::atlas_slot(uint32_t(set), i, uint32_t(slot), layers);
    uint8_t* dst = b.rgba.data() + i * C * C * C * 4;
    for (size_t z = 0; z < C; ++z)
      for (size_t y = 0; y < C; ++y) {
        const size_t g = size_t(gutter);
        const size_t src = ((size_t(s.z) + g + z) * dims[1] + s.y + g + y) * dims[0] + s.x + g;
        std::memcpy(dst + ((z * C + y) * C) * 4, atlas.data() + src * 4, C * 4);
      }
  }
  return b;
}

Result<CubeBlock> cube_block_from_set(const CubeSet& set) {
  const CubeSet* sets[1] = {&set};
  auto atlas = pack_atlas_rgba8(sets, set.cube_size, 0);
  if (!atlas.ok()) return atlas.error();
  return cube_block_from_atlas(*atlas, atlas_dims(1, set.cube_size, set.colours), set.cube_size, set.colours, 0,
                               set.cube_size, 0);
}

std::vector<uint8_t> assemble_atlas(std::span<const CubeBlock* const> blocks, int slot, int colours, int gutter,
                                    std::array<uint32_t, 3>& dims) {
  const uint32_t layers = pack::atlas_layers(uint32_t(colours));
  const uint32_t cubes = pack::cube_count(uint32_t(colours));
  const size_t S = size_t(slot);
  dims = {uint32_t(4 * S), uint32_t(4 * S), uint32_t(blocks.size() * layers * S)};
  const size_t texels = size_t(dims[0]) * dims[1] * dims[2];
  std::vector<uint8_t> atlas(texels * 4, 0);
  const int G = gutter;
  for (size_t m = 0; m < blocks.size(); ++m) {
    const int C = blocks[m]->cube_size;
    const GutterTable gutters(C, colours);
    for (uint32_t i = 0; i < cubes; ++i) {
      const pack::AtlasSlot s = pack::atlas_slot(uint32_t(m), i, uint32_t(slot), layers);
      // The cube at [G, G+C) of its slot with its gutter around it; the rest of the slot is 0.
      for (int z = -G; z < C + G; ++z)
        for (int y = -G; y < C + G; ++y)
          for (int x = -G; x < C + G; ++x) {
            const TexelSource src = gutters(int(i), {x, y, z});
            const uint8_t* texel = blocks[m]->rgba.data() +
                                   (size_t(src.cube) * C * C * C + (size_t(src.texel[2]) * C + src.texel[1]) * C + src.texel[0]) * 4;
            const size_t dst = (((s.z + size_t(z + G)) * dims[1] + s.y + size_t(y + G)) * dims[0] + s.x + size_t(x + G)) * 4;
            std::memcpy(atlas.data() + dst, texel, 4);
          }
    }
  }
  return atlas;
}

Result<std::map<std::string, PackedObject>> read_packed_objects(const std::string& path) {
  auto reader = PackReader::open(path);
  if (!reader.ok()) return reader.error();
  const pack::SectionEntry* objs = reader->find(pack::kKindObjects);
  const pack::SectionEntry* atls = reader->find(pack::kKindAtlas);
  if (!objs) return make_error(Errc::not_found, path + ": the pack has no OBJS section");
  auto objects = reader->read(*objs, true);
  if (!objects.ok()) return objects.error();
  std::map<std::string, PackedObject> out;
  const size_t count = objs->dims[0];
  if (count == 0) return out;
  const size_t record = objects->size() / count;
  if (record < sizeof(pack::ObjectParams)) return make_error(Errc::corrupt, path + ": OBJS records too small");
  SectionData atlas;
  if (atls) {
    auto a = reader->read(*atls, true);
    if (!a.ok()) return a.error();
    atlas = std::move(*a);
  }
  for (size_t i = 0; i < count; ++i) {
    PackedObject po;
    std::memcpy(&po.params, objects->bytes().data() + i * record, sizeof(pack::ObjectParams));
    po.params.name[sizeof(po.params.name) - 1] = 0;
    const std::string name(po.params.name);
    if (po.params.flags & pack::kObjectHasCubes) {
      if (!atls) return make_error(Errc::corrupt, path + ": object \"" + name + "\" has cubes but there is no ATLS");
      auto block = cube_block_from_atlas(
          std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(atlas.data()), atlas.size()),
          {atls->dims[0], atls->dims[1], atls->dims[2]}, int(atls->params[pack::kAtlasSlotSize]),
          int(atls->params[pack::kAtlasColours]), int(po.params.atlas_set), int(po.params.cube_size),
          int(atls->params[pack::kAtlasGutter]));
      if (!block.ok()) return make_error(block.error().code, path + ": object \"" + name + "\": " + block.error().message);
      po.cubes = std::move(*block);
    }
    out.emplace(name, std::move(po));
  }
  return out;
}

EncodedVolume encode_volume(const Volume& volume) {
  EncodedVolume e;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  bool integral = true;
  for (float v : volume.data) {
    lo = std::min(lo, v), hi = std::max(hi, v);
    integral = integral && v == std::nearbyint(v);
  }
  if (volume.data.empty()) lo = hi = 0;
  e.min = lo, e.max = hi;
  const size_t n = volume.data.size();
  if (integral && lo >= 0 && hi <= 255) {
    e.element_type = pack::kElemU8;
    e.bytes.resize(n);
    for (size_t i = 0; i < n; ++i) e.bytes[i] = std::byte(uint8_t(volume.data[i]));
  } else if (integral && lo >= 0 && hi <= 65535) {
    e.element_type = pack::kElemU16;
    e.bytes.resize(n * 2);
    for (size_t i = 0; i < n; ++i) {
      const uint16_t v = uint16_t(volume.data[i]);
      std::memcpy(e.bytes.data() + 2 * i, &v, 2);
    }
  } else {
    e.element_type = pack::kElemF32;
    e.bytes.resize(n * 4);
    std::memcpy(e.bytes.data(), volume.data.data(), n * 4);
  }
  return e;
}

Status add_boundary_field(PackWriter& writer, const std::array<int64_t, 3>& dims, const std::array<float, 3>& spacing,
                          const std::vector<uint16_t>& object_of_voxel, size_t object_count, pack::Codec codec) {
  if (object_count > 255 || object_of_voxel.empty()) return {};
  const std::vector<uint8_t> objects(object_of_voxel.begin(), object_of_voxel.end());
  const std::array<uint32_t, 3> d{uint32_t(dims[0]), uint32_t(dims[1]), uint32_t(dims[2])};
  const BoundaryFieldOptions options;
  const BoundaryFieldResult field = make_boundary_field(d, objects, options);
  SectionShape s;
  s.element_type = pack::kElemU8, s.channels = 2, s.rank = 3;
  for (size_t a = 0; a < 3; ++a) s.dims[a] = d[a], s.spacing[a] = spacing[a];
  s.value_range[0] = 0;
  s.value_range[1] = float(*std::max_element(objects.begin(), objects.end()));
  s.params[pack::kBoundarySigmaMilli] = uint32_t(std::lround(options.sigma * 1000));
  return writer.add(pack::kKindBoundary, 0, s, std::as_bytes(std::span(field.texels)), codec);
}

}  // namespace limner::detail
