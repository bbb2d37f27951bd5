// The bake pipeline: recipe in, one illustration pack out (docs/pipeline.md).
// Stages: load inputs, select samples, colour transfer + cube synthesis per object (in parallel),
// shared tiling, pack assembly (atomic write).
#pragma once

#include <array>
#include <atomic>
#include <cstring>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "limner/pack.h"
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

// ---- texture features (baker/src/pipeline/texture_features.cpp) ----
// Intensity and spatial statistics of a texture with values in [0,1] (volume values normalised by
// the value range, image pixels as Rec. 709 luma). Spatial: gradient magnitude from forward
// differences (3D scaled by sqrt(2/3) so that isotropic textures measure as in a 2D slice) and
// the mean absolute difference at lag 4 (contrast at a coarser scale).
struct TextureFeatures {
  double mean = 0, sigma = 0;
  std::array<double, 16> histogram{};          // of values, sums to 1
  double gradient = 0;                         // mean gradient magnitude
  std::array<double, 8> gradient_histogram{};  // bins at sqrt(g / 0.5) * 8 (edges 0.5 (b/8)^2), sums to 1
  double contrast = 0;                         // mean |v(p + 4 e) - v(p)| over the axes
};

// Unnormalised sums of the per-voxel features: these add over disjoint sets (cells, boxes).
struct FeatureSums {
  double count = 0, value = 0, value2 = 0, gradient = 0, contrast = 0;
  std::array<double, 16> histogram{};
  std::array<double, 8> gradient_histogram{};
  static constexpr size_t kFields = 5 + 16 + 8;
  TextureFeatures features() const;
};

// A scalar field in [0,1] over a grid, x fastest: the sample volume as the search sees it.
struct FeatureField {
  std::array<int64_t, 3> dims{0, 0, 0};
  std::vector<float> values;
  // Adds the voxels [x0, x1) of row (y, z); with `only`, those where only[x] != 0.
  void accumulate_row(int64_t x0, int64_t x1, int64_t y, int64_t z, FeatureSums& sums,
                      const uint8_t* only = nullptr) const;
};
// Normalises by [lo, hi] (scalar) or takes the luma (RGB, already in [0,1]).
FeatureField feature_field(const Volume& volume, float lo, float hi);

TextureFeatures features_of_image(const Image& image);  // luma of the (masked) pixels
TextureFeatures features_of_box(const FeatureField& field, const Box& box);
TextureFeatures features_of_region(const FeatureField& field, std::span<const uint8_t> region);
// Intensity |dmean| + |dsigma| + L1/2 of the histograms, plus spatial L1/2 of the gradient
// histograms + 2 |dgradient| + 2 |dcontrast|: each term in [0, 1], both parts weigh alike.
double feature_distance(const TextureFeatures& a, const TextureFeatures& b);

// ---- auto sample selection (baker/src/pipeline/sample_select.cpp, paper section 5) ----
// Feature sums of a volume on a coarse grid of cells (step^3 voxels, the last ones partial),
// as a summed-area table, so any cell-aligned box is scored in O(1). Built once per volume.
struct VolumeCells {
  FeatureField field;
  int64_t step = 4;
  std::array<int64_t, 3> cells{0, 0, 0};
  std::vector<double> table;  // (cells + 1)^3 x FeatureSums::kFields, inclusive prefix sums
  FeatureSums box_sums(std::array<int64_t, 3> c0, std::array<int64_t, 3> c1) const;  // cells [c0, c1)
};
// step 0 = chosen from the volume size (at most about 150k cells, at least 2 voxels).
VolumeCells build_volume_cells(FeatureField field, int64_t step = 0);

struct SampleSearch {
  int64_t cube_size = 16;                         // C: boxes have every side >= 2C; sides 4C, 3C, 2C
  double inside_weight = 0.5, near_weight = 0.5;  // score terms for leaving the object's tissue
  double first_pass_inside = 0.9;                 // pass 1 takes only boxes at least this much inside
  // The largest box within this (times max(1, best)) of the pass's best score wins: more room
  // for size inside the region (pass 1), less where size would pull the box off the object.
  double size_tolerance_inside = 0.15, size_tolerance = 0.05;
};
struct SampleChoice {
  Box box;
  double distance = 0;     // feature_distance to the target
  double inside = 0;       // fraction of the box in the region
  double near = 0;         // fraction within C voxels of the region
  double score = 0;        // distance + the inside and near terms
  int pass = 0;            // 1: mostly inside the region, 2: whole dataset
  int64_t candidates = 0;  // boxes scored
};
// The largest box with the best-matching statistics over the whole volume, preferring boxes
// in (pass 1) or near (pass 2) `region` (on the cells' grid). size 0 = the volume is smaller than
// 2C on an axis.
SampleChoice search_sample(const VolumeCells& cells, std::span<const uint8_t> region,
                           const TextureFeatures& target, const SampleSearch& options);

// ---- object masks as OpenVDB level sets (baker/src/pipeline/mask_vdb.cpp, SPEC.md "MASK") ----
struct MaskObject {
  std::string name;    // the grid's name (ObjectParams.name); a name used twice gets "#2", "#3"...
  uint32_t label = 0;  // ObjectParams.label, stored as the grid's int metadata "limner_label"
};
// The MaskObject of every OBJS record, in order (names up to their NUL).
inline std::vector<MaskObject> mask_objects(std::span<const pack::ObjectParams> records) {
  std::vector<MaskObject> out;
  for (const pack::ObjectParams& r : records) out.push_back({std::string(r.name, strnlen(r.name, sizeof r.name)), r.label});
  return out;
}
// The 1.2 MASK payload: one FloatGrid level set per object that has voxels, in `objects` order.
// object_of_voxel: per voxel (x fastest) the index into `objects` + 1, 0 = none. Values are signed
// distances in world units (spacing) to the object's voxel faces, negative exactly at its voxels.
Result<std::vector<std::byte>> encode_object_masks(std::array<int64_t, 3> dims, std::span<const uint16_t> object_of_voxel,
                                                   std::span<const MaskObject> objects, std::array<float, 3> spacing);
// Reads such a stream back to the dense index + 1 per voxel; refuses grids that are not FloatGrid
// level sets with a known, unique limner_label, values outside `dims`, and overlapping objects.
Result<std::vector<uint16_t>> decode_object_masks(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims,
                                                  std::span<const MaskObject> objects);

// Legacy 1.0/1.1 MASK: one Int32Grid "labels" holding ObjectParams.label per voxel, background 0.
// The encoder only writes fixtures of old packs; decode reads them for `limner-bake upgrade`.
Result<std::vector<std::byte>> encode_label_mask(std::array<int64_t, 3> dims, std::span<const int32_t> labels,
                                                 std::array<float, 3> spacing);
// A dense label array over `dims`; an active voxel outside `dims` is an error.
Result<std::vector<int32_t>> decode_label_mask(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims);

// ---- limner-bake upgrade (baker/src/pipeline/upgrade.cpp) ----
// A 1.0 / 1.1 pack as a validated 1.2 pack: MASK rewritten per object, LABL, GRAD and BRCK
// added (with `codec`), every other section's entry and bytes copied unchanged.
Result<std::vector<std::byte>> upgrade_pack_memory(const PackReader& old, pack::Codec codec);

struct UpgradeOptions {
  bool force = false;  // replace an existing output
};
struct UpgradeReport {
  uint64_t old_bytes = 0, new_bytes = 0;
  std::vector<std::string> written;  // the sections made anew (FourCCs)
};
// Nothing is written unless the whole upgraded pack validates; the output appears atomically.
Result<UpgradeReport> upgrade_pack(const std::string& in, const std::string& out, const UpgradeOptions& options);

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
  double sample_distance = 0;          // auto: feature distance of the box to the target
  double sample_inside = 0;            // auto: fraction of the box inside the object's region
  int sample_pass = 0;                 // auto: 1 = mostly inside the region, 2 = whole dataset
  int64_t region_voxels = 0;
  std::string texture_source;          // baked: "scan", "example" or "guided" (docs/solid.md)
  double texture_contrast = 0;         // of the object's scan region, texture_contrast() (1: a colour sample)
  float render_scale = 0;              // as baked (effective_render_scale)
  int example_factor = 0;              // solids: given example pixels per working pixel
  double example_pixel_mm = 0;         // solids: one given example pixel on the object, in mm
  double solid_seconds = 0;            // solids: synthesis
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
  std::vector<std::string> warnings;   // e.g. a carried view names an object the bake removed
};

// Bakes `recipe` into options.out. Never leaves a partial pack at options.out.
Result<BakeReport> bake(const Recipe& recipe, const BakeOptions& options);

// xxHash64 of a file's contents (streamed).
Result<uint64_t> hash_file(const std::string& path);

}  // namespace limner
