// Sample selection (baker/src/select/): where in the scan an object's 3D sample comes from. The
// largest box inside a mask, the texture features that compare a box, a region and a 2D example,
// and the search for the box whose features are closest to the example's (paper section 5).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "limner/volume.h"

namespace limner {

// ---- maximal box search (baker/src/select/max_box.cpp) ----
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

// ---- texture features (baker/src/select/texture_features.cpp) ----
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

// ---- auto sample selection (baker/src/select/sample_select.cpp, paper section 5) ----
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
SampleChoice search_sample(const VolumeCells& cells, std::span<const uint8_t> region, const TextureFeatures& target,
                           const SampleSearch& options);

}  // namespace limner
