// Pieces of the cube synthesis shared between its translation units and white-box tests.
#pragma once

#include <array>
#include <vector>

#include "limner/cubes.h"

namespace limner::cubes_detail {

using Block = std::vector<float>;  // C^3 voxels, channels interleaved, x fastest
using Origin = std::array<int64_t, 3>;
using FaceVolumes = std::array<std::vector<Block>, 3>;  // [axis][colour]

// Geometry of the constrained regions, in voxels (see docs/cubes.md). Forced regions are as thin
// as continuity allows: a cube's face layer comes from its face volume, the voxels next to an edge
// line from the edge volume, the voxels next to a corner from the corner volume. Everything
// between a forced region and what surrounds it is a graph cut inside a bounded region.
struct Geometry {
  int C = 0, h = 0;            // cube size; a face plane sits between layers h-1 and h of a face volume
  float band = 3;              // deepest reach of a face volume below its face layer (centre of the cut)
  float free_half = 1.5f;      // half width of the free region around that reach
  float ap = 0;                // its in-plane semi-axis, from the face centre
  float edge_core_min = 1.6f;  // smallest and largest radius of the forced edge core: it varies
  float edge_core = 2.2f;      // along the line, so the cut around it has no fixed distance
  float edge_r = 2.5f;         // width of the free shell around the edge core, where a face volume's edge cut runs
  float corner_r = 3;          // radius around a corner within which an edge volume's corner cut runs
  float reach_cost = 0;        // unary cost per voxel pasted outside a forced region (absolute units)
  int fuse_iterations = 200;   // conjugate-gradient steps of the seam fusion (0 = no fusion)
  int fuse_reach = 1;          // voxels on either side of a seam that the fusion may change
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
Geometry make_geometry(const CubeSynthesisOptions& options, double neighbour_mean);
CutStats apply_corner_volume(Block& edge, int direction, const Block& corner, int channels, const Geometry& g,
                             bool gradient_normalised);
CutStats apply_edge_volumes(Block& face, int axis, const std::array<Block, 3>& edges, int channels, const Geometry& g,
                            bool gradient_normalised, uint64_t seed);
// What quilting one cube needs, per face axis: the patch (its two face volumes, each on its own
// half), the per-voxel constraint (face layers, half-ellipsoids);
// `scored` lists the voxels (voxel * 3 + axis) on which candidate base blocks are compared.
struct CubePlan {
  std::array<Block, 3> patch;
  std::array<std::vector<uint8_t>, 3> constraint;
  std::vector<uint32_t> scored;
};
CubePlan plan_cube(const pack::CubeFaces& faces, const FaceVolumes& fv, int channels, const Geometry& g, uint64_t seed);
double block_mismatch(const Block& cube, const CubePlan& plan, int channels);
CutStats quilt_cube(Block& cube, const CubePlan& plan, int channels, const Geometry& g, bool gradient_normalised);
double block_activity(const Block& block, int C, int channels);
double edge_mismatch(const FaceVolumes& fv, int colours, int channels, const Geometry& g);

// Gradient-domain fusion of a quilted C^3 block: `source[v]` says which of `sources` voxel v was
// taken from; voxels with `forced[v]` keep their values, and so does every voxel farther than
// `reach` from a seam; the rest is solved so that neighbour differences match the sources'
// (pairs across a seam: the mean of both sources' differences).
void fuse_seams(Block& out, int C, int channels, const std::vector<const Block*>& sources,
                const std::vector<uint8_t>& source, const std::vector<uint8_t>& forced, int iterations, int reach);

// Shared voxels of two C^3 blocks at origins a and b, as a fraction of a block.
double block_overlap(const Origin& a, const Origin& b, int C);

// Draws sample blocks that overlap the blocks already taken as little as the sample allows, so
// that no two cubes, face volumes or edge volumes show the same texture.
class BlockPicker {
 public:
  BlockPicker(const Volume& sample, int C) : sample_(&sample), C_(C) {}
  // Largest overlap (fraction of a block's voxels) of a block at `o` with any taken block.
  double overlap(const Origin& o) const;
  // Up to `count` random origins with the lowest overlap bound reachable: bounds 0, 1/8, 1/4,
  // 1/2 and 1 are tried in turn, each with a budget of draws.
  std::vector<Origin> draw(SplitMix64& rng, int count) const;
  void take(const Origin& o) { taken_.push_back(o); }
  const std::vector<Origin>& taken() const { return taken_; }

 private:
  const Volume* sample_;
  int C_;
  std::vector<Origin> taken_;
};

}  // namespace limner::cubes_detail
