// Internals of the MASK codec: each object's narrow-band signed distance (mask_distance.cpp),
// the values of its level set (mask_vdb.cpp).
#pragma once

#include <array>
#include <climits>
#include <cstdint>
#include <span>
#include <vector>

namespace limner::mask {

struct VoxelBox {  // inclusive voxel bounds; empty while hi < lo
  std::array<int64_t, 3> lo{INT64_MAX, INT64_MAX, INT64_MAX}, hi{-1, -1, -1};
  bool empty() const { return hi[0] < lo[0]; }
};
// The bounds of each object's voxels: [o - 1] for the voxels holding o (1..count).
std::vector<VoxelBox> object_boxes(std::array<int64_t, 3> dims, std::span<const uint16_t> object_of_voxel,
                                   size_t count);
struct ObjectBand {
  std::array<int64_t, 3> lo{}, size{};  // the object's box grown by the band; may reach beyond the volume
  std::vector<float> distance;          // per box voxel, x fastest
};
// Signed distance (world units) from each voxel centre of `box` + band to the faces between the
// voxels holding `id` and the others (beyond the volume counts as other): negative exactly at the
// object's voxels, >= spacing / 2 in magnitude, clamped to +-half_width.
ObjectBand object_band(std::array<int64_t, 3> dims, std::span<const uint16_t> object_of_voxel, uint16_t id,
                       const VoxelBox& box, std::array<float, 3> spacing, float half_width);

}  // namespace limner::mask
