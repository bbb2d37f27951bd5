// Pieces of the bake shared by its translation units (not public).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "limner/cubes.h"
#include "limner/pack_format.h"
#include "limner/result.h"
#include "limner/volume.h"

namespace limner::detail {

// One object's cube set as the atlas stores it: RGBA8, cube-major (cube i at i * C^3 * 4),
// x fastest inside a cube. Carrying these bytes (not floats) makes reuse and cubes_from exact.
struct CubeBlock {
  int cube_size = 0;
  int colours = 2;
  std::vector<uint8_t> rgba;
};

Result<CubeBlock> cube_block_from_set(const CubeSet& set);
// Set `set` of an atlas with dims {4S, 4S, M*L*S}.
Result<CubeBlock> cube_block_from_atlas(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot,
                                        int colours, int set, int cube_size);
// The pack atlas of all blocks (same colours), slot S = max cube size; unused slot texels repeat
// the cube's border (clamp-to-edge, as pack_atlas_rgba8 does).
std::vector<uint8_t> assemble_atlas(std::span<const CubeBlock* const> blocks, int slot, int colours,
                                    std::array<uint32_t, 3>& dims);

// The cube sets of the objects of an existing pack, by object name.
struct PackedObject {
  pack::ObjectParams params{};
  CubeBlock cubes;
};
Result<std::map<std::string, PackedObject>> read_packed_objects(const std::string& path);

// The scalar volume as the SVOL section stores it.
struct EncodedVolume {
  uint8_t element_type = pack::kElemF32;
  std::vector<std::byte> bytes;
  float min = 0, max = 0;
};
EncodedVolume encode_volume(const Volume& volume);

std::string hex64(uint64_t v);

}  // namespace limner::detail
