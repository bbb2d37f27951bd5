// Pieces of the cube synthesis shared between its translation units and white-box tests.
#pragma once

#include <array>
#include <vector>

#include "limner/cubes.h"

namespace limner::cubes_detail {

using Block = std::vector<float>;                        // C^3 voxels, channels interleaved, x fastest
using Origin = std::array<int64_t, 3>;
using FaceVolumes = std::array<std::vector<Block>, 3>;   // [axis][colour]

inline constexpr int kSlab = 1;  // face layers forced to come from the face volume

// Geometry of the constrained regions, in voxels (see docs/cubes.md).
struct Geometry {
  int C = 0, h = 0;            // cube size; a face plane sits between layers h-1 and h of a face volume
  float r0 = 0, r1 = 0;        // half-cylinder core (taken from the edge volume) and cut radius
  float rc0 = 0, rc1 = 0;      // corner ball core (taken from the corner volume) and cut radius
  float an_pos = 0, an_neg = 0, ap = 0;  // half-ellipsoid semi-axes: normal (+/- side), in-plane
};

struct CutStats {
  double cost = 0;
  int64_t pairs = 0;
  int cuts = 0;
};

Status check_sample(const Volume& sample, int cube_size, int colours);
Block extract(const Volume& sample, const Origin& origin, int C);
Origin random_origin(SplitMix64& rng, const Volume& sample, int C);
double neighbour_mean(const Volume& sample);
Geometry make_geometry(int C);
CutStats apply_corner_volume(Block& edge, int direction, const Block& corner, int channels, const Geometry& g,
                             bool gradient_normalised);
CutStats apply_edge_volumes(Block& face, int axis, const std::array<Block, 3>& edges, int channels,
                            const Geometry& g, bool gradient_normalised);
// What quilting one cube needs, per face axis: the patch (its two face volumes, each on its own
// half) and the per-voxel constraint (slabs, half-ellipsoids); `scored` lists the free voxels
// (voxel * 3 + axis) on which candidate base blocks are compared with the patches.
struct CubePlan {
  std::array<Block, 3> patch;
  std::array<std::vector<uint8_t>, 3> constraint;
  std::vector<uint32_t> scored;
};
CubePlan plan_cube(const pack::CubeFaces& faces, const FaceVolumes& fv, int channels, const Geometry& g);
double block_mismatch(const Block& cube, const CubePlan& plan, int channels);
CutStats quilt_cube(Block& cube, const CubePlan& plan, int channels, const Geometry& g, bool gradient_normalised);
double block_activity(const Block& block, int C, int channels);
double edge_mismatch(const FaceVolumes& fv, int colours, int channels, const Geometry& g);

}  // namespace limner::cubes_detail
