// The MASK section's codec (SPEC.md "MASK"): object labels <-> an OpenVDB grid stream, one
// FloatGrid level set per object (1.2), or the legacy Int32Grid of labels (1.0/1.1). format/'s
// one OpenVDB target: the reader core stays zstd + xxHash, and a player that draws from LABL and
// BNDY never links it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "limner/pack_format.h"
#include "limner/result.h"

namespace limner {

struct MaskObject {
  std::string name;    // the grid's name (ObjectParams.name); a name used twice gets "#2", "#3"...
  uint32_t label = 0;  // ObjectParams.label, stored as the grid's int metadata "limner_label"
};
// The MaskObject of every OBJS record, in order (names up to their NUL).
inline std::vector<MaskObject> mask_objects(std::span<const pack::ObjectParams> records) {
  std::vector<MaskObject> out;
  for (const pack::ObjectParams& r : records)
    out.push_back({std::string(r.name, strnlen(r.name, sizeof r.name)), r.label});
  return out;
}
// The 1.2 MASK payload: one FloatGrid level set per object that has voxels, in `objects` order.
// object_of_voxel: per voxel (x fastest) the index into `objects` + 1, 0 = none. Values are signed
// distances in world units (spacing) to the object's voxel faces, negative exactly at its voxels.
Result<std::vector<std::byte>> encode_object_masks(std::array<int64_t, 3> dims,
                                                   std::span<const uint16_t> object_of_voxel,
                                                   std::span<const MaskObject> objects, std::array<float, 3> spacing);
// Reads such a stream back to the dense index + 1 per voxel; refuses grids that are not FloatGrid
// level sets with a known, unique limner_label, values outside `dims`, and overlapping objects.
Result<std::vector<uint16_t>> decode_object_masks(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims,
                                                  std::span<const MaskObject> objects);

// Every grid of a MASK stream as its own .vdb file (one-grid stream: OpenVDB's tools, pyopenvdb,
// Blender and Houdini read it), named after the grid, in stream order.
struct MaskGridFile {
  std::string grid_name;
  std::vector<std::byte> vdb;
};
Result<std::vector<MaskGridFile>> split_mask_grids(std::span<const std::byte> vdb_bytes);

// Legacy 1.0/1.1 MASK: one Int32Grid "labels" holding ObjectParams.label per voxel, background 0.
// The encoder only writes fixtures of old packs; decode reads them for `limner-bake upgrade`.
Result<std::vector<std::byte>> encode_label_mask(std::array<int64_t, 3> dims, std::span<const int32_t> labels,
                                                 std::array<float, 3> spacing);
// A dense label array over `dims`; an active voxel outside `dims` is an error.
Result<std::vector<int32_t>> decode_label_mask(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims);

}  // namespace limner
