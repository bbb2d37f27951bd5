// The one atlas codec of the baker (ATLS layout of pack_format.h, slot placement by
// pack::atlas_slot): `cubes` and `bake` both quantise cube sets to CubeBlocks, place blocks with
// their gutters into an atlas, and take blocks back out of one (rebake reuse, cubes_from).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "cubes/text.h"
#include "limner/cubes.h"

namespace limner {

std::array<uint32_t, 3> atlas_dims(int set_count, int slot_size, int colours) {
  const uint32_t s = uint32_t(slot_size);
  return {4 * s, 4 * s, uint32_t(set_count) * pack::atlas_layers(uint32_t(colours)) * s};
}

Result<CubeBlock> quantize_cubes(const CubeSet& s) {
  if (s.cube_size <= 0 || (s.channels != 1 && s.channels != 3) ||
      s.texels.size() != s.cube_voxels() * size_t(s.channels) * size_t(s.cube_count()))
    return make_error(Errc::invalid_argument, "atlas: the cube set is inconsistent");
  CubeBlock b;
  b.cube_size = s.cube_size;
  b.colours = s.colours;
  const size_t texels = s.cube_voxels() * size_t(s.cube_count());
  b.rgba.resize(texels * 4);
  auto to8 = [](float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  const float lo = s.value_min, span = s.value_max > s.value_min ? s.value_max - s.value_min : 1.0f;
  for (size_t i = 0; i < texels; ++i) {
    const float* t = s.texels.data() + i * size_t(s.channels);
    uint8_t* o = b.rgba.data() + i * 4;
    if (s.channels == 3)
      o[0] = to8(t[0]), o[1] = to8(t[1]), o[2] = to8(t[2]);
    else
      o[0] = o[1] = o[2] = to8((t[0] - lo) / span);
    o[3] = 255;
  }
  return b;
}

CubeSet dequantize_cubes(const CubeBlock& b) {
  CubeSet out;
  out.cube_size = b.cube_size;
  out.channels = 3;
  out.colours = b.colours;
  out.texels.resize(b.rgba.size() / 4 * 3);
  for (size_t i = 0; i < b.rgba.size() / 4; ++i)
    for (size_t k = 0; k < 3; ++k) out.texels[i * 3 + k] = float(b.rgba[i * 4 + k]) / 255.0f;
  return out;
}

Result<std::vector<uint8_t>> assemble_atlas(std::span<const CubeBlock* const> blocks, int slot_size, int gutter) {
  if (blocks.empty()) return make_error(Errc::invalid_argument, "atlas: no cube sets");
  if (gutter < 0 || gutter > int(pack::kMaxAtlasGutter))
    return make_error(Errc::invalid_argument, text::cat("atlas: gutter must be 0 or 1, is ", gutter));
  const int k = blocks[0]->colours;
  const uint32_t cubes = pack::cube_count(uint32_t(k));
  for (size_t m = 0; m < blocks.size(); ++m) {
    const CubeBlock& b = *blocks[m];
    if (b.colours != k) return make_error(Errc::invalid_argument, "atlas: cube sets have different colour counts");
    if (b.cube_size <= 0 || b.cube_size + 2 * gutter > slot_size)
      return make_error(Errc::invalid_argument,
                        text::cat("atlas: set ", m, " has cubes of ", b.cube_size, " texels and a gutter of ", gutter,
                                  ", slot size is ", slot_size));
    if (b.rgba.size() != size_t(b.cube_size) * b.cube_size * b.cube_size * cubes * 4)
      return make_error(Errc::invalid_argument, text::cat("atlas: set ", m, " is inconsistent"));
  }
  const auto dims = atlas_dims(int(blocks.size()), slot_size, k);
  const uint32_t layers = pack::atlas_layers(uint32_t(k)), S = uint32_t(slot_size);
  std::vector<uint8_t> atlas(static_cast<size_t>(dims[0]) * dims[1] * dims[2] * 4, 0);
  const int G = gutter;
  for (size_t m = 0; m < blocks.size(); ++m) {
    const CubeBlock& b = *blocks[m];
    const size_t C = size_t(b.cube_size);
    const GutterTable gutters(b.cube_size, k);
    for (uint32_t i = 0; i < cubes; ++i) {
      const pack::AtlasSlot s = pack::atlas_slot(uint32_t(m), i, S, layers);
      // The cube at [G, G+C) of its slot, its gutter around it; the rest stays 0 (SPEC.md ATLS).
      for (int z = -G; z < int(C) + G; ++z)
        for (int y = -G; y < int(C) + G; ++y)
          for (int x = -G; x < int(C) + G; ++x) {
            const TexelSource src = gutters(int(i), {x, y, z});
            const size_t from = size_t(src.cube) * C * C * C + (size_t(src.texel[2]) * C + size_t(src.texel[1])) * C +
                                size_t(src.texel[0]);
            const size_t to =
                ((size_t(s.z) + size_t(z + G)) * dims[1] + s.y + size_t(y + G)) * dims[0] + s.x + size_t(x + G);
            std::memcpy(atlas.data() + to * 4, b.rgba.data() + from * 4, 4);
          }
    }
  }
  return atlas;
}

Result<CubeBlock> extract_atlas_set(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot_size,
                                    int colours, int set, int cube_size, int gutter) {
  if (slot_size <= 0 || cube_size <= 0 || gutter < 0 || cube_size + 2 * gutter > slot_size || colours < 2 ||
      colours > 4 || set < 0)
    return make_error(Errc::invalid_argument, text::cat("atlas: bad slot size ", slot_size, ", cube size ", cube_size,
                                                        ", colours ", colours, " or set ", set));
  const uint32_t S = uint32_t(slot_size), layers = pack::atlas_layers(uint32_t(colours));
  if (dims[0] != 4 * S || dims[1] != 4 * S || dims[2] % (layers * S) != 0)
    return make_error(Errc::corrupt, text::cat("atlas: dims ", dims[0], "x", dims[1], "x", dims[2],
                                               " do not fit slot size ", S, " with ", layers, " layers per set"));
  const uint32_t sets = dims[2] / (layers * S);
  if (uint32_t(set) >= sets) return make_error(Errc::not_found, text::cat("atlas holds ", sets, " sets, no set ", set));
  if (atlas.size() != size_t(dims[0]) * dims[1] * dims[2] * 4)
    return make_error(Errc::corrupt, text::cat("atlas: ", atlas.size(), " bytes, dims need ",
                                               size_t(dims[0]) * dims[1] * dims[2] * 4));
  CubeBlock b;
  b.cube_size = cube_size;
  b.colours = colours;
  const size_t C = size_t(cube_size), G = size_t(gutter);
  const uint32_t cubes = pack::cube_count(uint32_t(colours));
  b.rgba.resize(cubes * C * C * C * 4);
  for (uint32_t i = 0; i < cubes; ++i) {
    const pack::AtlasSlot s = pack::atlas_slot(uint32_t(set), i, S, layers);
    uint8_t* dst = b.rgba.data() + i * C * C * C * 4;
    for (size_t z = 0; z < C; ++z)
      for (size_t y = 0; y < C; ++y) {
        const size_t src = ((size_t(s.z) + G + z) * dims[1] + s.y + G + y) * dims[0] + s.x + G;
        std::memcpy(dst + ((z * C + y) * C) * 4, atlas.data() + src * 4, C * 4);
      }
  }
  return b;
}

Result<std::vector<uint8_t>> pack_atlas_rgba8(std::span<const CubeSet* const> sets, int slot_size, int gutter) {
  if (sets.empty()) return make_error(Errc::invalid_argument, "atlas: no cube sets");
  std::vector<CubeBlock> blocks;
  for (size_t m = 0; m < sets.size(); ++m) {
    auto b = quantize_cubes(*sets[m]);
    if (!b) return make_error(b.error().code, text::cat("atlas: set ", m, " is inconsistent"));
    blocks.push_back(std::move(*b));
  }
  std::vector<const CubeBlock*> views;
  for (const CubeBlock& b : blocks) views.push_back(&b);
  return assemble_atlas(views, slot_size, gutter);
}

Result<CubeSet> unpack_atlas_set(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot_size,
                                 int colours, int set, int cube_size, int gutter) {
  auto block = extract_atlas_set(atlas, dims, slot_size, colours, set, cube_size, gutter);
  if (!block) return std::move(block).error();
  return dequantize_cubes(*block);
}

}  // namespace limner
