// RGBA8 cube atlas (ATLS layout of pack_format.h: slot placement by pack::atlas_slot).
#include <algorithm>
#include <cmath>
#include <string>

#include "cubes/text.h"
#include "limner/cubes.h"

namespace limner {

std::array<uint32_t, 3> atlas_dims(int set_count, int slot_size, int colours) {
  const uint32_t s = uint32_t(slot_size);
  return {4 * s, 4 * s, uint32_t(set_count) * pack::atlas_layers(uint32_t(colours)) * s};
}

Result<std::vector<uint8_t>> pack_atlas_rgba8(std::span<const CubeSet* const> sets, int slot_size, int gutter) {
  if (sets.empty()) return make_error(Errc::invalid_argument, "atlas: no cube sets");
  if (gutter < 0 || gutter > int(pack::kMaxAtlasGutter))
    return make_error(Errc::invalid_argument, text::cat("atlas: gutter must be 0 or 1, is ", gutter));
  const int k = sets[0]->colours;
  for (size_t m = 0; m < sets.size(); ++m) {
    const CubeSet& s = *sets[m];
    if (s.colours != k) return make_error(Errc::invalid_argument, "atlas: cube sets have different colour counts");
    if (s.cube_size <= 0 || s.cube_size + 2 * gutter > slot_size)
      return make_error(Errc::invalid_argument, text::cat("atlas: set ", m, " has cubes of ", s.cube_size, " texels and a gutter of ",
                                                          gutter, ", slot size is ", slot_size));
    if ((s.channels != 1 && s.channels != 3) || s.texels.size() != s.cube_voxels() * size_t(s.channels) * size_t(s.cube_count()))
      return make_error(Errc::invalid_argument, text::cat("atlas: set ", m, " is inconsistent"));
  }
  const auto dims = atlas_dims(int(sets.size()), slot_size, k);
  const uint32_t layers = pack::atlas_layers(uint32_t(k)), S = uint32_t(slot_size);
  std::vector<uint8_t> atlas(static_cast<size_t>(dims[0]) * dims[1] * dims[2] * 4, 0);
  auto to8 = [](float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  for (size_t m = 0; m < sets.size(); ++m) {
    const CubeSet& s = *sets[m];
    const int C = s.cube_size, ch = s.channels;
    const float lo = s.value_min, span = s.value_max > s.value_min ? s.value_max - s.value_min : 1.0f;
    const GutterTable gutters(C, k);
    for (int i = 0; i < s.cube_count(); ++i) {
      const pack::AtlasSlot slot = pack::atlas_slot(uint32_t(m), uint32_t(i), S, layers);
      // The cube at [G, G+C) of its slot, its gutter around it; the rest stays 0 (SPEC.md ATLS).
      for (int z = -gutter; z < C + gutter; ++z)
        for (int y = -gutter; y < C + gutter; ++y)
          for (int x = -gutter; x < C + gutter; ++x) {
            const TexelSource src = gutters(i, {x, y, z});
            const float* t = s.cube(src.cube) + size_t((src.texel[2] * C + src.texel[1]) * C + src.texel[0]) * ch;
            uint8_t* o = atlas.data() + ((size_t(slot.z + uint32_t(z + gutter)) * dims[1] + (slot.y + uint32_t(y + gutter))) * dims[0] +
                                         (slot.x + uint32_t(x + gutter))) * 4;
            if (ch == 3) {
              o[0] = to8(t[0]), o[1] = to8(t[1]), o[2] = to8(t[2]);
            } else {
              o[0] = o[1] = o[2] = to8((t[0] - lo) / span);
            }
            o[3] = 255;
          }
    }
  }
  return atlas;
}

Result<CubeSet> unpack_atlas_set(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot_size,
                                 int colours, int set, int cube_size, int gutter) {
  if (slot_size <= 0 || cube_size <= 0 || gutter < 0 || cube_size + 2 * gutter > slot_size || colours < 2 || colours > 4 ||
      set < 0)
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
  CubeSet out;
  out.cube_size = cube_size;
  out.channels = 3;
  out.colours = colours;
  const int C = cube_size;
  out.texels.resize(out.cube_voxels() * 3 * size_t(out.cube_count()));
  for (int i = 0; i < out.cube_count(); ++i) {
    const pack::AtlasSlot slot = pack::atlas_slot(uint32_t(set), uint32_t(i), S, layers);
    float* cube = out.cube(i);
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x) {
          const uint32_t g = uint32_t(gutter);
          const uint8_t* t = atlas.data() + ((size_t(slot.z + g + uint32_t(z)) * dims[1] + (slot.y + g + uint32_t(y))) * dims[0] +
                                             (slot.x + g + uint32_t(x))) * 4;
          float* o = cube + size_t((z * C + y) * C + x) * 3;
          for (int k = 0; k < 3; ++k) o[k] = float(t[k]) / 255.0f;
        }
  }
  return out;
}

}  // namespace limner
