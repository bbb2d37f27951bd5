// Small synthetic packs for the runtime tests, built with PackWriter (and the baker's MASK
// encoder, in fixture_mask.cpp only).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "limner/pack_format.h"

namespace limner::test {

// 32^3 u8 volume, background value 10. Object "red" (label 5): a ball at (10, 16, 16) r 7,
// value 200. Object "green" (label 9): a ball at (22, 16, 16) r 7, value 120. Atlas: S = 4,
// k = 2, two sets; set 0 is red-dominant, set 1 green-dominant, every texel different.
// Tiling 8^3 (render scale 4) of pseudo-random cubes. Opacity tables: 0 above value 0.3.
struct FixtureOptions {
  bool segmented = true;  // MASK + label objects, else value-range objects
  float silhouette_strength = 0.0f;
  float ambient = 0.35f, diffuse = 0.65f;
  float opacity = 1.0f;  // table level above the threshold
  int rank3_tf = 0;      // > 0: a 2D table with this many gradient bins
  // OBJS as a newer minor may write it (SPEC.md OBJS): records longer than 160 bytes, the bytes
  // past 160 filled with 0xA5, which readers must skip.
  uint32_t object_record_size = sizeof(pack::ObjectParams);
  uint32_t object_count = 2;                     // > 2: hidden objects without cubes added (labels 100, 101, ...)
  uint16_t version_minor = pack::kVersionMinor;  // the header's minor version (resealed)
  bool oblique_tiling = false;                   // TILE params[4] = 1: the lattice turned (SPEC.md "Texture lookup")
  bool metric_lookup = false;                    // TILE params[5] = 1: the lookup scaled by the spacing
  std::array<float, 3> spacing{1, 1, 1};         // SVOL and MASK voxel size in mm
  int32_t value_offset = 0;                      // SVOL params[0]: the voxels stored as value - offset, the same values
  bool stored_gradients = false;                 // a GRAD section (SVOL params[1] = 0), else the player derives it
};

struct Fixture {
  std::array<uint32_t, 3> dims{32, 32, 32};
  std::vector<uint8_t> volume;
  std::vector<uint8_t> labels;  // object index + 1 per voxel (0 none), as the renderer densifies it
  std::vector<uint16_t> tiling;
  std::vector<uint8_t> atlas;  // RGBA8 16 x 16 x 8
  uint32_t slot = 4, sets = 2;
  bool oblique_tiling = false;
  bool metric_lookup = false;
  std::array<float, 3> spacing{1, 1, 1};
  std::vector<pack::ObjectParams> objects;
  std::vector<std::byte> pack;  // the complete pack
};

Fixture make_fixture(const FixtureOptions& options = {});

// The MASK payload (1.2, one level set per object) of a dense OBJS index + 1 volume (0 = none).
std::vector<std::byte> mask_stream(const std::vector<uint8_t>& object_of_voxel, const std::array<uint32_t, 3>& dims,
                                   const std::vector<pack::ObjectParams>& objects,
                                   const std::array<float, 3>& spacing = {1, 1, 1});

// Writes bytes to a file (for the CLI tests).
void write_file(const std::string& path, const std::vector<std::byte>& bytes);

}  // namespace limner::test
