// Colour transfer from a 2D example illustration to a volume (Lu & Ebert 2005, section 3):
// cluster the l-alpha-beta colour distributions of example and source with Gaussians that share
// their area across the three channels, map source clusters to example clusters by area (Eq. 1),
// and recolour each voxel by the inverse-distance blend of per-cluster mean/sigma transfers
// (Eq. 2, 3), then remap each channel monotonically onto the example's distribution (the blend
// of Eq. 3 distorts it; docs/color.md, "Marginals"). The colour space is Reinhard et al. 2001
// (RGB -> LMS -> log10 -> l-alpha-beta), not CIELab. Choices the paper leaves open are documented in docs/color.md.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "limner/result.h"
#include "limner/volume.h"

namespace limner {

// ---- colour space (baker/src/color/lab.cpp) ----
// Added to LMS before log10 so black stays finite (one 8-bit step: log10 of it is about -2.4).
inline constexpr float kLmsEpsilon = 1.0f / 255.0f;
using Lab = std::array<float, 3>;  // l, alpha, beta
Lab rgb_to_lab(const std::array<float, 3>& rgb);
std::array<float, 3> lab_to_rgb(const Lab& lab);  // not clamped; callers clamp to [0,1]
// The LMS -> RGB matrix used by lab_to_rgb: the exact inverse of the published RGB -> LMS matrix.
std::array<std::array<float, 3>, 3> lms_to_rgb_matrix();

// ---- example shrinking (baker/src/color/shrink.cpp) ----
// Examples larger than max_pixels are subsampled by the smallest integer factor f that fits:
// one pixel per f x f block (at a fixed pseudo-random place in it, so regular patterns do not
// alias) with its mask value, no averaging, so the colour
// distribution the clusters are fitted to keeps its means and sigmas (a box filter shrinks the
// sigmas of every textured region). Images that already fit are returned unchanged.
int example_shrink_factor(int width, int height, int max_pixels);  // 1 = unchanged
Image shrink_example(Image image, int max_pixels);

// ---- clusters ----
// One Gaussian cluster: per-channel mean and sigma in l-alpha-beta, and its area (weight),
// which is the same on all three channel histograms. For luminance-only (scalar) fits the three
// entries of mean and sigma are equal, as the paper's [c, c, c].
struct ColorCluster {
  float mean[3] = {0, 0, 0};
  float sigma[3] = {1, 1, 1};
  float area = 0;  // areas of a fit sum to 1
};

// A fitted cluster set with the histograms it was fitted to (for reports and plots).
struct ColorFit {
  int channels = 3;  // 3 = colour, 1 = luminance only (scalar source)
  std::vector<ColorCluster> clusters;
  float fit_error = 0;  // see FitOptions; < threshold unless max reached
  bool reached_threshold = false;
  std::array<float, 3> range_min{0, 0, 0};  // channel value ranges of the samples (V in Eq. 2)
  std::array<float, 3> range_max{0, 0, 0};
  std::array<std::vector<float>, 3> histogram;  // per channel, bins over [min,max], sums to 1
  int64_t sample_count = 0;
};

// Fitting: expectation-maximisation of a diagonal-covariance Gaussian mixture on the samples
// (which gives each cluster one weight shared by the three channel histograms), starting from one
// cluster and adding the split (of one cluster along its widest channel) that raises the likelihood
// most in a short trial fit. fit_error is the largest difference
// between the cumulative channel histogram and the cumulative quantized mixture, over channels
// and bins (a Kolmogorov-Smirnov distance, in [0,1]).
struct FitOptions {
  float threshold = 0.05f;  // stop when fit_error < threshold, in (0,1)
  int min_clusters = 1;     // the source fit uses the example's cluster count here
  // Clusters smaller than this share of the samples do not count toward min_clusters: outliers
  // (a few black voxels at a mask border) must not take the place of a real region. The mapping
  // step merges them into a neighbour group.
  float min_counted_area = 0.01f;
  int max_clusters = 12;
  int histogram_bins = 128;
  int max_em_iterations = 50;
  int max_fit_samples = 60000;  // EM runs on a deterministic strided subset beyond this
};

// samples: n * channels floats (l-alpha-beta, or luminance only when channels == 1).
Result<ColorFit> fit_clusters(std::span<const float> samples, int channels, const FitOptions& options);

// ---- mapping (Eq. 1) ----
struct ClusterMapping {
  std::vector<int> source_to_example;    // one entry per source cluster
  std::vector<std::vector<int>> groups;  // per example cluster: the source clusters merged into it
  double error = 0;                      // sum over merged groups of (s'_j - e_f(j))^2
  std::string search;                    // "exhaustive", "greedy-sorted", "partitions", ...
};
// source_areas.size() >= example_areas.size() >= 1; both sum to 1.
Result<ClusterMapping> map_clusters(std::span<const float> source_areas, std::span<const float> example_areas,
                                    std::span<const ColorCluster> source_clusters = {});

// ---- transfer ----
struct TransferOptions {
  enum class Method { clusters, reinhard };
  Method method = Method::clusters;
  float threshold = 0.05f;  // fit error threshold, in (0,1)
  int max_clusters = 12;
  // q(D) = 1 / D^p, evaluated as (D_min / D)^p so it is scale free; weight_epsilon is added to
  // D^2 (normalised units) so a voxel exactly on a centre stays finite. p = 2, 4, 8, 16 are fast
  // paths; 8 is the default (measured in bench/color_transfer, docs/color.md).
  float weight_power = 8.0f;
  float weight_epsilon = 1e-12f;
  // After Eq. 3, remap each l-alpha-beta channel monotonically so its distribution over the
  // region equals the example's (the clusters method only; docs/color.md, "Marginals").
  bool match_marginals = true;
  bool progress = false;  // progress bar on stderr when it is a terminal
  // Scalar sources: the output colour is a function of the scalar alone, so it is tabulated at
  // kScalarLookupSize values and interpolated linearly (false = evaluate Eq. 2/3 per voxel).
  bool scalar_lookup_table = true;
  FitOptions fit;  // bins, EM limits; its threshold and max_clusters are set from above
};
inline constexpr int kScalarLookupSize = 4096;

struct TransferReport {
  TransferOptions::Method method = TransferOptions::Method::clusters;
  ColorFit source, example;
  ClusterMapping mapping;
  bool source_is_scalar = true;
  float source_scalar_min = 0, source_scalar_max = 0;  // normalisation range of scalar sources
  int64_t region_voxels = 0;
  int64_t example_pixels = 0;
  double fit_seconds = 0;           // clustering of example and source (and mapping)
  double transfer_seconds = 0;      // per-voxel recolouring (wall clock)
  double transfer_cpu_seconds = 0;  // the same step in process CPU time, all threads together
};

// Recolours `source` (1 channel scalar, or 3 channel RGB in [0,1]) from `example`.
// source_region: empty = every voxel, else voxel_count() bytes, non-zero = inside; voxels outside
// are black in the result. The example region is example.mask (empty = whole image).
// Returns an RGB volume (channels 3, values in [0,1]) on the source grid.
// Errors: empty region, NaN/Inf in the region or example, an example without colour variance,
// a threshold outside (0,1).
Result<Volume> transfer_colors(const Volume& source, std::span<const uint8_t> source_region, const Image& example,
                               const TransferOptions& options, TransferReport* report = nullptr);

// The example's side of a transfer, its first step: the region's pixels in l-alpha-beta (dithered
// by one 8-bit step) and their clusters. Transfers from one example with the same options (the
// objects of a bake) share one. Errors: as transfer_colors for the example and the options.
struct ExampleColours {
  std::vector<float> lab;  // 3 floats per pixel of the example's region
  ColorFit fit;
};
Result<ExampleColours> fit_example_colours(const Image& example, const TransferOptions& options);
// transfer_colors with the example's side made before by fit_example_colours(example, options).
Result<Volume> transfer_colors(const Volume& source, std::span<const uint8_t> source_region,
                               const ExampleColours& example, const TransferOptions& options,
                               TransferReport* report = nullptr);

// The report as JSON text, and an SVG of the channel histograms with the fitted Gaussians over
// them (paper Fig. 3 g, h), source and example side by side.
std::string transfer_report_json(const TransferReport& report);
std::string transfer_plot_svg(const TransferReport& report);

// Colour-distribution distance in l-alpha-beta: sliced Wasserstein-1 distance over a fixed set
// of `directions` unit directions (deterministic), between two sets of RGB samples (n * 3 floats).
// Raw l-alpha-beta is dominated by l (its spread is ~10x that of alpha and beta); `standardise`
// divides each channel by rgb_a's standard deviation first so chroma counts equally.
double sliced_wasserstein_lab(std::span<const float> rgb_a, std::span<const float> rgb_b, int directions = 64,
                              int max_samples = 100000, bool standardise = false);

}  // namespace limner
