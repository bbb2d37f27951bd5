// CPU precomputation for the GPU: gradients and the empty-space brick grid.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "scene.h"

namespace limner::rt {

// RGBA8 per voxel: rgb = unit world-space gradient * 0.5 + 0.5, a = |gradient| of the normalised
// value per voxel, clamped to 1 (SPEC OTFN gradient bins). Central differences, clamped borders.
std::vector<uint8_t> compute_gradients(const Scene& scene, float* max_magnitude = nullptr);

// Coarse min/max grid over bricks of `brick` voxels (each brick also covers a one-voxel border,
// the reach of trilinear filtering), with the segmented objects present in each brick.
struct BrickGrid {
  uint32_t brick = 8;
  std::array<uint32_t, 3> dims{};
  std::vector<uint16_t> vmin, vmax;        // normalised value range per brick
  std::vector<uint32_t> object_offsets;    // CSR over bricks: objects (index + 1) present
  std::vector<uint8_t> objects;
  size_t count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
};
BrickGrid build_bricks(const Scene& scene, uint32_t brick);

// What the skipping pass needs to know of each object.
struct ObjectActivity {
  bool active = false;  // visible and opacity > 0
  uint32_t table = 0;   // opacity table index
};

// Skip distance per brick: 0 = may contribute; d >= 1 = every brick within Chebyshev distance
// d - 1 contributes nothing (capped at 255). Conservative: a brick is active if any object it
// holds is active and its opacity table is non-zero anywhere in the brick's value range.
std::vector<uint8_t> compute_skip_distances(const Scene& scene, const BrickGrid& grid,
                                            const std::vector<ObjectActivity>& objects,
                                            const std::vector<float>& tf);

}  // namespace limner::rt
