// The BNDY boundary field (format/SPEC.md "BNDY"): per voxel the object and a margin from
// Gaussian-smoothed object indicators, so the renderer can draw smooth outlines, not staircases.
// The baker's object-mask stage (baker/src/mask/): what it derives from the labels for the GPU.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "limner/pack_format.h"

namespace limner {

struct BoundaryFieldOptions {
  float sigma = 1.0f;      // voxels; the smoothing of the object indicators
  int fit_iterations = 6;  // steps of the local margin fit that keeps each object's volume
  // Called after each of the field's steps() passes (a progress bar), or empty.
  std::function<void()> step_done;
  int steps() const { return 3 + 2 * fit_iterations; }  // smoothing, occupancies, each fit, texels
};

struct BoundaryFieldResult {
  std::vector<pack::BoundaryTexel> texels;  // x fastest, as the BNDY payload
  std::vector<double> volume_ratio;         // per object value: reconstructed volume / voxel count
  uint64_t mixed_cells = 0;                 // voxels whose cell to +1 holds more than one object
  uint64_t active_voxels = 0;               // voxels the fit adjusted (another object among the 26 neighbours)
};

// objects: OBJS index + 1 per voxel (0 = none), x fastest, dims[0] * dims[1] * dims[2] values.
// Every voxel centre keeps its own object; the margins are then fitted locally so that what the
// renderer's lookup encloses keeps each object's voxel volume nearby: thin sheets and rods
// neither vanish nor shrink, staircases are smoothed.
BoundaryFieldResult make_boundary_field(const std::array<uint32_t, 3>& dims, std::span<const uint8_t> objects,
                                        const BoundaryFieldOptions& options = {});

}  // namespace limner
