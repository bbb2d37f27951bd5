// Per-voxel colour transfer (paper Eq. 2, 3) and the Reinhard global baseline.
// Each source cluster i contributes c_i = a_i * c_v + b_i per channel (a = sigma_e / sigma_s,
// b = mean_e - a * mean_s, precomputed), blended by q(D_i) = 1 / (D_i^p + eps) where D_i is the
// distance to the cluster centre with each channel divided by the source's value range.
// The blended colour is then remapped per channel onto the example's marginals (marginals.h).
// Scalar sources are luminance-only: c_v = [l, l, l] with l the l-alpha-beta luminance of the grey
// [c, c, c], c normalised to [0,1] over the region; D_i = |l - mean_i| / V_l (paper 3.2).
#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

#include "limner/color_transfer.h"
#include "limner/progress.h"
#include "marginals.h"
#include "small_helpers.h"

namespace limner {
namespace {

using Clock = std::chrono::steady_clock;
// Zeroed output of n floats. Large outputs ask for transparent huge pages first: zero-filling
// fresh 4 KiB pages one fault at a time cost ten times the transfer itself on the test machine.
void allocate_zeroed(std::vector<float>& v, size_t n) {
  v.clear();
  v.reserve(n);
  constexpr uintptr_t kPage = 4096;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(v.data()) + kPage - 1) & ~(kPage - 1);
  const uintptr_t end = reinterpret_cast<uintptr_t>(v.data() + n) & ~(kPage - 1);
  if (n * sizeof(float) >= (size_t(8) << 20) && end > begin)
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advisory; failure is harmless
  v.resize(n);
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct ClusterTransform {
  float mean[3];
  float a[3], b[3];
};

struct TransferModel {
  std::vector<ClusterTransform> clusters;
  float inv_range[3] = {1, 1, 1};
  bool luminance_only = false;
  int power_kind = 0;  // 1: p=2, 2: p=4, 3: p=8, 4: p=16, 0: general pow
  float half_power = 2;
  float epsilon = 1e-6f;
};

// q(D) = 1 / D^p, normalised by the nearest cluster: q_i = (D_min^2 / D_i^2)^(p/2), so the weights
// do not depend on the scale of D (a fixed epsilon added to D^p would swamp small distances).
inline float relative_weight(const TransferModel& m, float ratio) {
  switch (m.power_kind) {
    case 1: return ratio;
    case 2: return ratio * ratio;
    case 3: {
      const float r2 = ratio * ratio;
      return r2 * r2;
    }
    case 4: {
      const float r2 = ratio * ratio, r4 = r2 * r2;
      return r4 * r4;
    }
    default: return std::pow(ratio, m.half_power);
  }
}

constexpr int kMaxModelClusters = 64;

// Eq. 2 and 3 for one l-alpha-beta colour.
inline Lab apply_model(const TransferModel& m, const float c[3]) {
  if (m.clusters.size() == 1) {
    const auto& t = m.clusters[0];
    return {t.a[0] * c[0] + t.b[0], t.a[1] * c[1] + t.b[1], t.a[2] * c[2] + t.b[2]};
  }
  float d2[kMaxModelClusters];
  float nearest = std::numeric_limits<float>::infinity();
  const size_t n = m.clusters.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& t = m.clusters[i];
    const float d0 = (c[0] - t.mean[0]) * m.inv_range[0];
    float d = d0 * d0;
    if (!m.luminance_only) {
      const float d1 = (c[1] - t.mean[1]) * m.inv_range[1], d2c = (c[2] - t.mean[2]) * m.inv_range[2];
      d += d1 * d1 + d2c * d2c;
    }
    d2[i] = d + m.epsilon;
    nearest = std::min(nearest, d2[i]);
  }
  float total = 0, acc[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const auto& t = m.clusters[i];
    const float q = relative_weight(m, nearest / d2[i]);
    total += q;
    for (int j = 0; j < 3; ++j) acc[j] += q * (t.a[j] * c[j] + t.b[j]);
  }
  const float inv = 1.0f / total;
  return {acc[0] * inv, acc[1] * inv, acc[2] * inv};
}

inline std::array<float, 3> to_display(const Lab& lab) {
  std::array<float, 3> rgb = lab_to_rgb(lab);
  for (float& v : rgb) v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
  return rgb;
}

inline float grey_luminance(float c) { return rgb_to_lab({c, c, c})[0]; }

// Deterministic uniform value in [-0.5, 0.5) from an index (splitmix64).
inline float dither(uint64_t index) {
  uint64_t z = index + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<float>(z >> 40) * (1.0f / 16777216.0f) - 0.5f;
}

bool is_integer_type(VoxelType t) {
  return t == VoxelType::u8 || t == VoxelType::i8 || t == VoxelType::u16 || t == VoxelType::i16 ||
         t == VoxelType::u32 || t == VoxelType::i32;
}

// Quantization step of integer-stored scalar data (after scl_slope): the smallest gap between
// distinct values in an evenly strided sample of the region. 0 for float data.
float quantization_step(const Volume& v, const std::vector<int64_t>& region_index) {
  if (!is_integer_type(v.stored_type) || region_index.empty()) return 0.0f;
  const size_t n = region_index.size(), m = std::min<size_t>(n, 1 << 20);
  std::vector<float> values(m);
  for (size_t i = 0; i < m; ++i) values[i] = v.data[static_cast<size_t>(region_index[i * n / m])];
  std::sort(values.begin(), values.end());
  float step = 0;
  for (size_t i = 1; i < m; ++i) {
    const float gap = values[i] - values[i - 1];
    if (gap > 0 && (step == 0 || gap < step)) step = gap;
  }
  return step;
}

TransferModel build_model(const ColorFit& source, const ColorFit& example, const std::vector<int>& to_example,
                          const TransferOptions& options, bool luminance_only) {
  TransferModel m;
  m.luminance_only = luminance_only;
  for (int j = 0; j < 3; ++j) m.inv_range[j] = 1.0f / std::max(source.range_max[j] - source.range_min[j], 1e-6f);
  const float p = options.weight_power;
  m.power_kind = p == 2.0f ? 1 : p == 4.0f ? 2 : p == 8.0f ? 3 : p == 16.0f ? 4 : 0;
  m.half_power = 0.5f * p;
  m.epsilon = options.weight_epsilon;
  for (size_t i = 0; i < source.clusters.size(); ++i) {
    const ColorCluster& s = source.clusters[i];
    const ColorCluster& e = example.clusters[to_example[i]];
    ClusterTransform t;
    for (int j = 0; j < 3; ++j) {
      t.mean[j] = s.mean[j];
      t.a[j] = e.sigma[j] / std::max(s.sigma[j], 1e-12f);
      t.b[j] = e.mean[j] - t.a[j] * s.mean[j];
    }
    m.clusters.push_back(t);
  }
  return m;
}

// The Eq. 3 output at an even stride of the region's voxels (their exact values, not the
// dithered fit samples: these are the colours the voxels get), matched to the example's marginals.
// source_colour(k, c) writes region voxel k's l-alpha-beta colour ([l,l,l] for scalars) to c.
template <class SourceColour>
color::MarginalMap output_marginals(const TransferModel& model, int64_t region_voxels,
                                    const SourceColour& source_colour, const std::vector<float>& example_lab) {
  constexpr int64_t kMaxSamples = 200000;
  const int64_t m = std::min(region_voxels, kMaxSamples);
  std::vector<float> output(static_cast<size_t>(m) * 3);
  tbb::parallel_for(int64_t(0), m, [&](int64_t k) {
    float c[3];
    source_colour(k * region_voxels / m, c);
    const Lab lab = apply_model(model, c);
    for (size_t j = 0; j < 3; ++j) output[static_cast<size_t>(k) * 3 + j] = lab[j];
  });
  return color::match_marginals(output, example_lab);
}

std::string voxel_text(const VolumeGrid& g, int64_t index) {
  const int64_t x = index % g.dims[0], y = (index / g.dims[0]) % g.dims[1], z = index / (g.dims[0] * g.dims[1]);
  char text[80];
  std::snprintf(text, sizeof text, "(%lld,%lld,%lld)", static_cast<long long>(x), static_cast<long long>(y),
                static_cast<long long>(z));
  return text;
}

Status check_transfer_options(const TransferOptions& options) {
  if (!(options.threshold > 0.0f && options.threshold < 1.0f))
    return make_error(Errc::invalid_argument,
                      "threshold must lie strictly between 0 and 1 (got " + std::to_string(options.threshold) + ")");
  if (!(options.weight_power > 0.0f) || !(options.weight_epsilon > 0.0f))
    return make_error(Errc::invalid_argument, "weight power and epsilon must be positive");
  return {};
}

// The fit's options: the example's first (min_clusters 1), then the source's with at least as many.
FitOptions fit_options(const TransferOptions& options) {
  FitOptions fit = options.fit;
  fit.threshold = options.threshold;
  fit.max_clusters = options.method == TransferOptions::Method::reinhard ? 1 : options.max_clusters;
  fit.min_clusters = 1;
  return fit;
}

}  // namespace

Result<ExampleColours> fit_example_colours(const Image& example, const TransferOptions& options) {
  if (Status st = check_transfer_options(options); !st.ok()) return st.error();
  const size_t pixels = static_cast<size_t>(example.width) * static_cast<size_t>(example.height);
  if (example.rgb.size() != pixels * 3 || (!example.mask.empty() && example.mask.size() != pixels))
    return make_error(Errc::invalid_argument, "example image data does not match its size");
  ExampleColours out;
  std::vector<float>& example_lab = out.lab;
  example_lab.reserve(pixels * 3);
  for (size_t p = 0; p < pixels; ++p) {
    if (!example.mask.empty() && example.mask[p] == 0) continue;
    const float* c = &example.rgb[p * 3];
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
      return make_error(Errc::bad_input, "example has a NaN or infinite pixel at (" +
                                             std::to_string(p % example.width) + "," +
                                             std::to_string(p / example.width) + ")");
    // Dithered by one 8-bit step so flat colours fit as narrow Gaussians, not deltas.
    const uint64_t key = static_cast<uint64_t>(p) * 3;
    const Lab lab =
        rgb_to_lab({c[0] + dither(key) / 255.0f, c[1] + dither(key + 1) / 255.0f, c[2] + dither(key + 2) / 255.0f});
    example_lab.insert(example_lab.end(), lab.begin(), lab.end());
  }
  if (example_lab.empty()) return make_error(Errc::bad_input, "example region is empty (mask selects no pixels)");
  {
    // Flat: every channel spans less than half an 8-bit step over the example region.
    float lo_rgb[3] = {1e30f, 1e30f, 1e30f}, hi_rgb[3] = {-1e30f, -1e30f, -1e30f};
    for (size_t p = 0; p < pixels; ++p) {
      if (!example.mask.empty() && example.mask[p] == 0) continue;
      for (int j = 0; j < 3; ++j)
        lo_rgb[j] = std::min(lo_rgb[j], example.rgb[p * 3 + j]),
        hi_rgb[j] = std::max(hi_rgb[j], example.rgb[p * 3 + j]);
    }
    float spread = 0;
    for (int j = 0; j < 3; ++j) spread = std::max(spread, hi_rgb[j] - lo_rgb[j]);
    if (spread < 0.5f / 255.0f)
      return make_error(Errc::bad_input, "example has no colour variance (its region is one flat colour)");
  }
  auto fit = fit_clusters(example_lab, 3, fit_options(options));
  if (!fit) return std::move(fit).error();
  out.fit = std::move(*fit);
  return out;
}

Result<Volume> transfer_colors(const Volume& source, std::span<const uint8_t> source_region, const Image& example,
                               const TransferOptions& options, TransferReport* report) {
  const auto start = Clock::now();
  auto colours = fit_example_colours(example, options);
  if (!colours) return std::move(colours).error();
  auto out = transfer_colors(source, source_region, *colours, options, report);
  if (report) report->fit_seconds = seconds_since(start) - report->transfer_seconds;  // the example's fit included
  return out;
}

Result<Volume> transfer_colors(const Volume& source, std::span<const uint8_t> source_region,
                               const ExampleColours& example, const TransferOptions& options, TransferReport* report) {
  const auto start = Clock::now();
  if (Status st = check_transfer_options(options); !st.ok()) return st.error();
  if (source.channels != 1 && source.channels != 3)
    return make_error(Errc::invalid_argument, "source must have 1 (scalar) or 3 (RGB) channels");
  const int64_t voxels = source.grid.voxel_count();
  if (source.data.size() != static_cast<size_t>(voxels * source.channels))
    return make_error(Errc::invalid_argument, "source data size does not match its dims");
  if (!source_region.empty() && source_region.size() != static_cast<size_t>(voxels))
    return make_error(Errc::invalid_argument, "source region mask does not match the source dims");
  auto inside = [&](int64_t i) { return source_region.empty() || source_region[static_cast<size_t>(i)] != 0; };
  const int ch = source.channels;

  // Source region: finite check, scalar range.
  int64_t region_voxels = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int64_t i = 0; i < voxels; ++i) {
    if (!inside(i)) continue;
    ++region_voxels;
    for (int j = 0; j < ch; ++j) {
      const float v = source.data[static_cast<size_t>(i * ch + j)];
      if (!std::isfinite(v))
        return make_error(Errc::bad_input, std::string("source has a ") + (std::isnan(v) ? "NaN" : "infinite") +
                                               " voxel at " + voxel_text(source.grid, i));
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  if (region_voxels == 0) return make_error(Errc::bad_input, "source region is empty");

  const std::vector<float>& example_lab = example.lab;
  const int64_t example_count = static_cast<int64_t>(example_lab.size() / 3);

  // Source samples: luminance of normalised grey for scalars, l-alpha-beta for colour.
  const bool scalar = ch == 1;
  const float scalar_scale = hi > lo ? 1.0f / (hi - lo) : 0.0f;
  auto normalised = [&](float v) { return hi > lo ? (v - lo) * scalar_scale : 0.5f; };
  const int sample_ch = scalar ? 1 : 3;
  std::vector<int64_t> region_index;
  region_index.reserve(static_cast<size_t>(region_voxels));
  for (int64_t i = 0; i < voxels; ++i)
    if (inside(i)) region_index.push_back(i);
  // Fit samples are dithered by one quantization step (integer scalars, 8-bit colour) so that
  // discrete levels fit as narrow Gaussians rather than deltas; the transfer uses exact values.
  const float step = scalar ? quantization_step(source, region_index) : 0.0f;
  const float rgb_step = !scalar && source.stored_type == VoxelType::rgb8 ? 1.0f / 255.0f : 0.0f;
  std::vector<float> source_samples(static_cast<size_t>(region_voxels) * sample_ch);
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, region_voxels, 8192), [&](const tbb::blocked_range<int64_t>& r) {
    for (int64_t k = r.begin(); k != r.end(); ++k) {
      const int64_t i = region_index[static_cast<size_t>(k)];
      const uint64_t key = static_cast<uint64_t>(k) * 3;
      if (scalar) {
        const float v = source.data[static_cast<size_t>(i)] + step * dither(key);
        source_samples[static_cast<size_t>(k)] = grey_luminance(normalised(v));
      } else {
        const float* c = &source.data[static_cast<size_t>(i * 3)];
        const Lab lab = rgb_to_lab(
            {c[0] + rgb_step * dither(key), c[1] + rgb_step * dither(key + 1), c[2] + rgb_step * dither(key + 2)});
        for (int j = 0; j < 3; ++j) source_samples[static_cast<size_t>(k * 3 + j)] = lab[j];
      }
    }
  });

  // Clustering: the example first, then the source with at least as many clusters.
  FitOptions fit = fit_options(options);
  const bool reinhard = options.method == TransferOptions::Method::reinhard;
  const ColorFit* example_fit = &example.fit;
  fit.min_clusters = static_cast<int>(example_fit->clusters.size());
  fit.max_clusters = std::max(fit.max_clusters, fit.min_clusters);
  auto source_fit = fit_clusters(source_samples, sample_ch, fit);
  if (!source_fit) return std::move(source_fit).error();
  std::vector<float> source_areas, example_areas;
  for (const auto& c : source_fit->clusters) source_areas.push_back(c.area);
  for (const auto& c : example_fit->clusters) example_areas.push_back(c.area);
  auto mapping = map_clusters(source_areas, example_areas, source_fit->clusters);
  if (!mapping) return std::move(mapping).error();
  const TransferModel model = build_model(*source_fit, *example_fit, mapping->source_to_example, options, scalar);
  auto exact_colour = [&](int64_t k, float c[3]) {
    const size_t i = static_cast<size_t>(region_index[static_cast<size_t>(k)]);
    if (scalar) {
      c[0] = c[1] = c[2] = grey_luminance(normalised(source.data[i]));
    } else {
      const Lab lab = rgb_to_lab({source.data[i * 3], source.data[i * 3 + 1], source.data[i * 3 + 2]});
      c[0] = lab[0], c[1] = lab[1], c[2] = lab[2];
    }
  };
  const color::MarginalMap marginals = !reinhard && options.match_marginals
                                           ? output_marginals(model, region_voxels, exact_colour, example_lab)
                                           : color::MarginalMap{};
  auto colour_of = [&](const float c[3]) {
    const Lab lab = apply_model(model, c);
    return to_display(marginals.empty() ? lab : marginals.apply(lab));
  };
  const double fit_seconds = seconds_since(start);

  // Transfer.
  const auto transfer_start = Clock::now();
  const double transfer_cpu_start = process_cpu_seconds();
  Volume out;
  out.grid = source.grid;
  out.channels = 3;
  out.stored_type = VoxelType::rgb8;
  allocate_zeroed(out.data, static_cast<size_t>(voxels) * 3);
  std::vector<float> table;
  const bool use_table = scalar && options.scalar_lookup_table;
  if (use_table) {
    table.resize(static_cast<size_t>(kScalarLookupSize) * 3);
    tbb::parallel_for(0, kScalarLookupSize, [&](int t) {
      const float l = grey_luminance(static_cast<float>(t) / (kScalarLookupSize - 1));
      const float c[3] = {l, l, l};
      const auto rgb = colour_of(c);
      for (int j = 0; j < 3; ++j) table[static_cast<size_t>(t) * 3 + j] = rgb[j];
    });
  }
  Progress progress("colour transfer", voxels, options.progress);
  constexpr int64_t kGrain = 16384;
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, voxels, kGrain), [&](const tbb::blocked_range<int64_t>& r) {
    float* dst = out.data.data();
    for (int64_t i = r.begin(); i != r.end(); ++i) {
      if (!inside(i)) continue;
      std::array<float, 3> rgb;
      if (use_table) {
        const float x =
            std::clamp(normalised(source.data[static_cast<size_t>(i)]), 0.0f, 1.0f) * (kScalarLookupSize - 1);
        const int t = std::min(static_cast<int>(x), kScalarLookupSize - 2);
        const float f = x - static_cast<float>(t);
        const float* a = &table[static_cast<size_t>(t) * 3];
        for (int j = 0; j < 3; ++j) rgb[j] = a[j] + f * (a[j + 3] - a[j]);
      } else if (scalar) {
        const float l = grey_luminance(normalised(source.data[static_cast<size_t>(i)]));
        const float c[3] = {l, l, l};
        rgb = colour_of(c);
      } else {
        const float* s = &source.data[static_cast<size_t>(i * 3)];
        const Lab lab = rgb_to_lab({s[0], s[1], s[2]});
        rgb = colour_of(lab.data());
      }
      dst[i * 3] = rgb[0], dst[i * 3 + 1] = rgb[1], dst[i * 3 + 2] = rgb[2];
    }
    progress.advance(static_cast<int64_t>(r.size()));
  });
  progress.finish();

  if (report) {
    report->method = options.method;
    report->source = std::move(*source_fit);
    report->example = *example_fit;
    report->mapping = std::move(*mapping);
    report->source_is_scalar = scalar;
    report->source_scalar_min = scalar ? lo : 0;
    report->source_scalar_max = scalar ? hi : 0;
    report->region_voxels = region_voxels;
    report->example_pixels = example_count;
    report->fit_seconds = fit_seconds;
    report->transfer_seconds = seconds_since(transfer_start);
    report->transfer_cpu_seconds = process_cpu_seconds() - transfer_cpu_start;
  }
  return out;
}

}  // namespace limner
