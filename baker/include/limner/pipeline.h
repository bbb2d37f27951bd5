// The bake pipeline: recipe in, one illustration pack out (docs/pipeline.md).
// Stages: load inputs, select samples, colour transfer + cube synthesis per object (in parallel),
// shared tiling, pack assembly (atomic write).
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "limner/recipe.h"
#include "limner/result.h"
#include "limner/volume.h"

namespace limner {

// ---- maximal box search (baker/src/pipeline/max_box.cpp) ----
// A binary 3D mask, x fastest. Non-zero = inside.
struct MaskView {
  std::array<int64_t, 3> dims{0, 0, 0};
  std::span<const uint8_t> inside;
};

// The largest axis-aligned box (by voxel count) lying entirely inside the mask with every side
// >= min_side (per axis). Exact: for every z-extent the AND-projection of the slab is searched
// for its largest rectangle (histogram/stack method); O(Z^2 X Y) over the mask's bounding box,
// pruned by volume bounds. size 0 = no such box.
Box largest_box(const MaskView& mask, std::array<int64_t, 3> min_side = {1, 1, 1});

// The best box of every z-extent (one per slab), sorted by volume, largest first; only boxes of
// at least `min_fraction` of the largest volume. The first is largest_box().
std::vector<Box> near_largest_boxes(const MaskView& mask, std::array<int64_t, 3> min_side, double min_fraction,
                                    size_t max_count = 64);

// ---- auto sample selection (baker/src/pipeline/sample_select.cpp) ----
// Texture statistics on luminance in [0,1]: mean, sigma and a 32-bin histogram (sums to 1).
struct TextureStats {
  double mean = 0, sigma = 0;
  std::array<double, 32> histogram{};
};
TextureStats stats_of_values(std::span<const float> values);  // values already in [0,1]
TextureStats stats_of_box(const Volume& volume, const Box& box, float lo, float hi);  // scalar, normalised
TextureStats stats_of_image(const Image& image);  // Rec. 709 luma of the (masked) pixels
// |dmean| + |dsigma| + half the L1 distance of the histograms (each term in [0,1]).
double stats_distance(const TextureStats& a, const TextureStats& b);

// Index of the candidate whose statistics are closest to `target` (0 when none given).
size_t pick_box_by_stats(const Volume& volume, std::span<const Box> candidates, float lo, float hi,
                         const TextureStats* target);

// ---- label mask as an OpenVDB grid (baker/src/pipeline/mask_vdb.cpp) ----
// Int32Grid "labels", index space = voxel (i,j,k), background 0, written with openvdb::io::Stream.
Result<std::vector<std::byte>> encode_label_mask(std::array<int64_t, 3> dims, std::span<const int32_t> labels,
                                                 std::array<float, 3> spacing);
// Reads such a stream back into a dense array over `dims` (tests, reuse checks).
Result<std::vector<int32_t>> decode_label_mask(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims);

// ---- the bake ----
struct BakeOptions {
  std::string out;                     // target pack path
  std::string reuse;                   // previous pack to reuse cubes from; empty = `out` if it exists
  bool force = false;                  // overwrite `out`
  int threads = 0;                     // 0 = all cores
  bool progress = true;                // bars on a terminal, one line per stage otherwise
  bool quiet = false;                  // no stage lines at all (tests)
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. by SIGINT) to stop: Errc::cancelled
};

struct ObjectReport {
  std::string name;
  uint32_t label = 0;                  // mask label in the pack
  uint64_t input_hash = 0;
  std::string source;                  // "baked", "reused", "cubes_from"
  Box sample;                          // the sample box used (baked objects)
  int64_t region_voxels = 0;
  double seconds = 0;                  // all of it; split below
  double select_seconds = 0, example_seconds = 0, transfer_seconds = 0, cubes_seconds = 0;
};

struct BakeReport {
  std::vector<ObjectReport> objects;
  std::vector<std::pair<std::string, double>> stage_seconds;  // in order
  uint64_t pack_bytes = 0;
  uint64_t atlas_bytes = 0;            // raw RGBA texels of all cube sets
  uint64_t full_texture_bytes = 0;     // the same textures at full volume resolution (RGBA8)
  uint64_t volume_bytes = 0;           // raw scalar volume as stored in the pack
};

// Bakes `recipe` into options.out. Never leaves a partial pack at options.out.
Result<BakeReport> bake(const Recipe& recipe, const BakeOptions& options);

// xxHash64 of a file's contents (streamed).
Result<uint64_t> hash_file(const std::string& path);

}  // namespace limner
