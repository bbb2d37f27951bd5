// What the runtime still computes for the GPU, from small tables only: empty-space skip
// distances over the pack's brick grid (they depend on which objects are shown), and coarser
// brick grids merged from it. Everything per voxel comes baked in the pack (GRAD, LABL, BRCK).
#pragma once

#include <cstdint>
#include <vector>

#include "limner/pack_gpu.h"
#include "scene.h"

namespace limner::rt {

// The grid of bricks `factor` times larger: min of minima, max of maxima, union of objects
// (SPEC.md BRCK: exactly what the baker would write for that brick size).
BrickGrid merge_bricks(const BrickGrid& grid, const std::array<uint32_t, 3>& volume_dims, uint32_t factor);

// What the skipping pass needs to know of each object.
struct ObjectActivity {
  bool active = false;  // visible and opacity > 0
  uint32_t table = 0;   // opacity table index
};

// Skip distance per brick: 0 = may contribute; d >= 1 = every brick within Chebyshev distance
// d - 1 contributes nothing (capped at 255). Conservative: a brick is active if any object it
// holds is active and its opacity table is non-zero anywhere in the brick's value range.
std::vector<uint8_t> compute_skip_distances(const Scene& scene, const BrickGrid& grid,
                                            const std::vector<ObjectActivity>& objects, const std::vector<float>& tf);

}  // namespace limner::rt
