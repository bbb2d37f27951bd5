// Solid texture synthesis from a 2D example (Kopf et al. 2007, "Solid Texture Synthesis from 2D
// Exemplars"): a periodic RGB volume whose slices along x, y and z each look like the example.
// Multi-resolution; at every level the solid alternates a search step (for voxels on a sparse
// grid, the nearest example neighbourhood of each of its three axis-aligned slice
// neighbourhoods, through a k-d tree on PCA-reduced neighbourhoods) and an optimisation step
// (each voxel becomes the robustly weighted mean of what the overlapping matches predict for it,
// with the histogram re-weighting that keeps the example's colour distribution).
//
// Guided ("texture by numbers", after Hertzmann et al. 2001): each example pixel and each voxel
// carries a guide value; matches then come from example regions whose guide agrees with the
// voxel's, so the guide volume decides where each material lies and the example how it looks.
// Details and measurements: docs/solid.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "limner/result.h"
#include "limner/volume.h"

namespace limner {

struct SolidOptions {
  std::array<int64_t, 3> size{64, 64, 64};  // voxels; each a power of two times the coarsest level
  int levels = 3;                           // pyramid levels (the coarsest solid is size / 2^(levels-1))
  int neighbourhood = 7;                    // slice neighbourhood side in pixels (odd)
  int pca_dims = 16;                        // neighbourhoods are searched in this many PCA dimensions
  std::vector<int> iterations{4, 3, 2};     // per level, coarsest first (the last entry repeats)
  float robust_power = 0.8f;                // r of Kopf et al.: weights |distance|^(r-2)
  float histogram_weight = 1.0f;            // strength of the histogram re-weighting (0 = off)
  // true: each voxel takes the example colour, among those its matches predict, nearest to
  // their weighted mean (as discrete solvers do). false: the mean itself, which with the
  // histogram matching below measured closer to the example (docs/solid.md).
  bool discrete = false;
  // After each optimisation, every channel's distribution is made the example's (quantiles).
  bool match_histograms = true;
  float search_eps = 0.5f;  // nanoflann's approximate search: within (1 + eps) of the nearest
  uint64_t seed = 1;
  // Guidance, both empty or both set: one value per example pixel (example.width * height) and
  // one per voxel of `size` (x fastest). Values in the same units on both sides.
  std::vector<float> example_guide;
  std::vector<float> solid_guide;
  float guide_weight = 1.0f;  // 1 = the guide counts as much as the whole colour neighbourhood
};

struct SolidReport {
  double seconds = 0;
  int levels = 0;
  int64_t searches = 0;  // nearest-neighbour queries, all levels
  std::vector<double> level_seconds;
  double final_energy = 0;  // mean squared neighbourhood distance at the finest level's last search
};

// An example made ready for synthesis: its pyramid and, per level, the neighbourhood vectors,
// their k-d tree and k-coherence sets. That is most of the work that does not depend on the
// solid, so solids from one example (several objects of a bake) share one. Immutable and
// thread-safe once made.
class PreparedExample {
 public:
  ~PreparedExample();
  PreparedExample(const PreparedExample&) = delete;
  PreparedExample& operator=(const PreparedExample&) = delete;
  struct Levels;  // internal (solid/solid_internal.h)
  const Levels& levels() const { return *levels_; }

 private:
  explicit PreparedExample(std::unique_ptr<Levels> levels);
  friend Result<std::shared_ptr<const PreparedExample>> prepare_example(const Image&, const SolidOptions&);
  std::unique_ptr<Levels> levels_;
};

// What a PreparedExample takes from the options: levels, neighbourhood, pca_dims, guide_weight
// and example_guide (size, solid_guide and the rest are the solid's). Errors: an example too
// small for the pyramid and neighbourhood, or with too few neighbourhoods inside its mask, an
// example guide of the wrong size.
Result<std::shared_ptr<const PreparedExample>> prepare_example(const Image& example, const SolidOptions& options);

// A solid of options.size voxels (RGB in [0,1], 3 channels, periodic along every axis) from
// `example` (its mask, if any, limits the neighbourhoods searched to those wholly inside).
// Errors: sizes that do not halve `levels - 1` times into at least a neighbourhood, guides of
// the wrong size, options that differ from those the example was prepared with.
Result<Volume> synthesize_solid(const PreparedExample& example, const SolidOptions& options,
                                SolidReport* report = nullptr);
// prepare_example, then synthesize_solid: for one solid from an example.
Result<Volume> synthesize_solid(const Image& example, const SolidOptions& options, SolidReport* report = nullptr);

// How much texture a scan region carries of its own: the standard deviation of its values over
// the scan's robust range (its 1st to 99th percentile). Resolution-free, unlike a correlation,
// which interpolation raises. Low for uniform tissue plus noise (CT soft tissue), high for bone,
// air-filled organs and brain regions (docs/solid.md has the values).
double texture_contrast(std::span<const float> region_values, float range_lo, float range_hi);
// The sums texture_contrast takes of a region's values, gathered in one pass for many regions.
struct RegionMoments {
  int64_t count = 0;
  double sum = 0, sum2 = 0;
  void add(float x) { sum += x, sum2 += double(x) * x, ++count; }
};
double texture_contrast_from(const RegionMoments& moments, float range_lo, float range_hi);
// The 1st and 99th percentiles of a scalar volume (of every 8th value).
std::array<float, 2> robust_range(std::span<const float> values);

// Below this texture_contrast, "auto" synthesizes the sample from the example; at or above it,
// the scan's own structure is used (docs/solid.md).
inline constexpr double kTextureContrastThreshold = 0.05;

}  // namespace limner
