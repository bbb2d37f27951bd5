// The 3D sample synthesized from the example (docs/solid.md): the example at the working scale
// where its features are a few pixels wide, the solid, and the guides of guided synthesis.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "limner/color_transfer.h"
#include "limner/solid.h"
#include "pipeline_internal.h"
#include "small_helpers.h"

namespace limner::detail {
namespace {

constexpr double kFeaturePixels = 4;  // working scale: the example's correlation length, in pixels
constexpr int kMaxWorkingSide = 256;  // the working example's longer side at most
constexpr int kSolidLevels = 3;
constexpr int kNeighbourhood = 7;
constexpr int kMinWorkingSide = 2 * kNeighbourhood << (kSolidLevels - 1);
constexpr int64_t kMinGuidedSide = int64_t(kNeighbourhood) << (kSolidLevels - 1);  // a guide's coarsest level

std::vector<float> luma(const Image& im) {
  std::vector<float> y(size_t(im.width) * size_t(im.height));
  for (size_t p = 0; p < y.size(); ++p)
    y[p] = 0.2126f * im.rgb[3 * p] + 0.7152f * im.rgb[3 * p + 1] + 0.0722f * im.rgb[3 * p + 2];
  return y;
}

// The first lag (along x and y, averaged) at which the luma's autocorrelation falls below 1/2.
double correlation_length(const Image& im) {
  const std::vector<float> y = luma(im);
  double mean = 0;
  for (float v : y) mean += v;
  mean /= double(std::max<size_t>(1, y.size()));
  double variance = 0;
  for (float v : y) variance += (v - mean) * (v - mean);
  variance /= double(std::max<size_t>(1, y.size()));
  if (variance < 1e-12) return 1;
  const int max_lag = std::min(64, std::min(im.width, im.height) / 2);
  double found[2] = {double(max_lag), double(max_lag)};
  for (int axis = 0; axis < 2; ++axis)
    for (int lag = 1; lag < max_lag; ++lag) {
      double sum = 0;
      int64_t count = 0;
      const int dx = axis == 0 ? lag : 0, dy = axis == 1 ? lag : 0;
      for (int r = 0; r + dy < im.height; r += 2)
        for (int c = 0; c + dx < im.width; ++c) {
          sum += (y[size_t(r) * size_t(im.width) + size_t(c)] - mean) *
                 (y[size_t(r + dy) * size_t(im.width) + size_t(c + dx)] - mean);
          ++count;
        }
      if (sum / double(std::max<int64_t>(1, count)) / variance < 0.5) {
        found[axis] = lag;
        break;
      }
    }
  return 0.5 * (found[0] + found[1]);
}

Image box_shrink(const Image& im, int f) {
  if (f <= 1) return im;
  Image out;
  out.width = im.width / f, out.height = im.height / f;
  out.rgb.assign(size_t(out.width) * size_t(out.height) * 3, 0.0f);
  if (!im.mask.empty()) out.mask.assign(size_t(out.width) * size_t(out.height), 1);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const size_t o = size_t(y) * size_t(out.width) + size_t(x);
      for (int j = 0; j < f; ++j)
        for (int i = 0; i < f; ++i) {
          const size_t p = size_t(y * f + j) * size_t(im.width) + size_t(x * f + i);
          for (int c = 0; c < 3; ++c) out.rgb[3 * o + size_t(c)] += im.rgb[3 * p + size_t(c)] / float(f * f);
          if (!im.mask.empty() && !im.mask[p]) out.mask[o] = 0;
        }
    }
  return out;
}

// l of l-alpha-beta, smoothed by a box of 3 along each axis (so that noise does not guide).
std::vector<float> example_guide(const Image& im) {
  std::vector<float> l(size_t(im.width) * size_t(im.height)), out(l.size());
  for (size_t p = 0; p < l.size(); ++p) l[p] = rgb_to_lab({im.rgb[3 * p], im.rgb[3 * p + 1], im.rgb[3 * p + 2]})[0];
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      float s = 0;
      int n = 0;
      for (int j = std::max(0, y - 1); j <= std::min(im.height - 1, y + 1); ++j)
        for (int i = std::max(0, x - 1); i <= std::min(im.width - 1, x + 1); ++i)
          s += l[size_t(j) * size_t(im.width) + size_t(i)], ++n;
      out[size_t(y) * size_t(im.width) + size_t(x)] = s / float(n);
    }
  return out;
}

std::vector<float> solid_guide(const Volume& rgb) {
  const auto d = rgb.grid.dims;
  std::vector<float> l(size_t(rgb.grid.voxel_count())), out(l.size());
  for (size_t v = 0; v < l.size(); ++v)
    l[v] = rgb_to_lab({rgb.data[3 * v], rgb.data[3 * v + 1], rgb.data[3 * v + 2]})[0];
  for (int64_t z = 0; z < d[2]; ++z)
    for (int64_t y = 0; y < d[1]; ++y)
      for (int64_t x = 0; x < d[0]; ++x) {
        float s = 0;
        for (int k = -1; k <= 1; ++k)
          for (int j = -1; j <= 1; ++j)
            for (int i = -1; i <= 1; ++i)  // periodic, as the solid
              s += l[size_t(((x + i + d[0]) % d[0]) +
                            d[0] * (((y + j + d[1]) % d[1]) + d[1] * ((z + k + d[2]) % d[2])))];
        out[size_t(x + d[0] * (y + d[1] * z))] = s / 27.0f;
      }
  return out;
}

// Catmull-Rom weights of the four samples around fraction t: sharper than trilinear, which would
// average away part of the texel-scale contrast that the synthesis made.
std::array<double, 4> catmull_rom(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return {0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t), 0.5 * (t3 - t2)};
}

// The periodic solid resampled (Catmull-Rom, wrapping) so that its cubes, drawn on the pack's
// oblique lattice (q = R p, SPEC.md "Texture lookup"), put the solid back in the volume's axes:
// out(x) = solid(R^T x). Slices along x, y and z then look like the example as the synthesis
// made them, in its orientation, while the lattice's faces stay off those planes. RGB solids.
Volume turn_for_oblique_tiling(const Volume& solid) {
  const auto d = solid.grid.dims;
  Volume out = solid;
  const double c[3] = {0.5 * double(d[0]), 0.5 * double(d[1]), 0.5 * double(d[2])};
  for (int64_t z = 0; z < d[2]; ++z)
    for (int64_t y = 0; y < d[1]; ++y)
      for (int64_t x = 0; x < d[0]; ++x) {
        const double p[3] = {double(x) + 0.5 - c[0], double(y) + 0.5 - c[1], double(z) + 0.5 - c[2]};
        std::array<std::array<int64_t, 4>, 3> tap;  // the four wrapped indices per axis
        std::array<std::array<double, 4>, 3> w;
        for (int a = 0; a < 3; ++a) {
          double s = c[a] - 0.5;
          for (int j = 0; j < 3; ++j) s += pack::oblique_tiling(j, a) * p[j];
          const int64_t i0 = int64_t(std::floor(s)), n = d[size_t(a)];
          w[size_t(a)] = catmull_rom(s - double(i0));
          for (int t = 0; t < 4; ++t) tap[size_t(a)][size_t(t)] = ((i0 + t - 1) % n + n) % n;
        }
        double acc[3] = {0, 0, 0};
        for (size_t k = 0; k < 4; ++k)
          for (size_t j = 0; j < 4; ++j)
            for (size_t i = 0; i < 4; ++i) {
              const double wt = w[0][i] * w[1][j] * w[2][k];
              const float* v = solid.data.data() + size_t(solid.grid.index(tap[0][i], tap[1][j], tap[2][k])) * 3;
              for (int m = 0; m < 3; ++m) acc[m] += wt * v[m];
            }
        float* o = out.data.data() + size_t(solid.grid.index(x, y, z)) * 3;
        for (int m = 0; m < 3; ++m) o[m] = float(std::clamp(acc[m], 0.0, 1.0));
      }
  return out;
}

}  // namespace

// The texture lookup's unit (SPEC.md "Texture lookup", metric space): the voxels' mean edge, so
// that a render scale spans as many voxels by volume as in voxel space.
float lookup_unit_mm(const VolumeGrid& g) {
  return float(std::cbrt(double(g.spacing[0]) * double(g.spacing[1]) * double(g.spacing[2])));
}

int pixel_mm_factor(const ExampleSpec& e, const VolumeGrid& grid) {
  return std::max(1, int(std::lround(0.5 * lookup_unit_mm(grid) / e.pixel_mm)));
}

float effective_render_scale(const ObjectSpec& o, const VolumeGrid& grid, float default_scale) {
  if (o.render_scale > 0) return o.render_scale;
  if (o.example && o.example->pixel_mm > 0)  // one working pixel (factor x pixel_mm) per texel
    return std::clamp(
        float(o.cube_size) * float(pixel_mm_factor(*o.example, grid)) * o.example->pixel_mm / lookup_unit_mm(grid),
        0.25f, 64.0f);
  if (default_scale > 0) return default_scale;
  return float(o.cube_size) / 2;  // a texel is half a voxel
}

// A texel a quarter of a voxel: at the scan samples' half voxel, a solid's features showed twice
// their size in the example, blurred by magnification (docs/solid.md, "Scale").
float solid_render_scale(int cube_size) { return std::max(0.25f, float(cube_size) / 4); }

Result<WorkingExample> working_example(const Image& full, const ExampleSpec& spec, const VolumeGrid& grid) {
  WorkingExample w;
  w.correlation_length = correlation_length(full);
  int f = spec.pixel_mm > 0 ? pixel_mm_factor(spec, grid)
                            : std::max(1, int(std::lround(w.correlation_length / kFeaturePixels)));
  f = std::max(f, (std::max(full.width, full.height) + kMaxWorkingSide - 1) / kMaxWorkingSide);
  f = std::max(1, std::min(f, std::min(full.width, full.height) / kMinWorkingSide));
  w.factor = f;
  w.image = box_shrink(full, f);
  if (std::min(w.image.width, w.image.height) < kMinWorkingSide)
    return make_error(Errc::bad_input, "the example (" + std::to_string(full.width) + "x" +
                                           std::to_string(full.height) + " pixels) is smaller than " +
                                           std::to_string(kMinWorkingSide) +
                                           " pixels on a side, too small for a solid texture");
  return w;
}

std::string example_key(const ExampleSpec& e) {
  std::string key = e.image + '\n' + e.mask + '\n' + std::to_string(e.pixel_mm);
  if (e.crop)
    for (int v : *e.crop) key += ',' + std::to_string(v);
  return key;
}

Result<Volume> example_solid(const WorkingExample& ex, int64_t side, uint64_t seed, const Volume* guided_by,
                             SharedExample& shared, SolidReport& report) {
  const auto start = SteadyClock::now();
  SolidOptions o;
  o.levels = kSolidLevels, o.neighbourhood = kNeighbourhood, o.seed = seed;
  o.size = {side, side, side};
  if (guided_by) {
    o.size = guided_by->grid.dims;
    o.example_guide = example_guide(ex.image);
    o.solid_guide = solid_guide(*guided_by);
  }
  auto prepared = shared.prepared[guided_by ? 1 : 0].get([&] { return prepare_example(ex.image, o); });
  if (!prepared.ok()) return prepared.error();
  auto solid = synthesize_solid(***prepared, o, &report);
  report.seconds = seconds_since(start);  // the preparation, where this object made it, included
  return solid;
}

int64_t solid_side(int cube_size) { return std::clamp<int64_t>(4 * int64_t(cube_size), 32, 128); }

Volume crop_for_solid(const Volume& v, int64_t max_side) {
  Box b;
  const int64_t step = int64_t(1) << (kSolidLevels - 1);
  for (size_t a = 0; a < 3; ++a) {
    b.size[a] = std::min(max_side, v.grid.dims[a]) / step * step;
    b.origin[a] = (v.grid.dims[a] - b.size[a]) / 2;
  }
  return crop(v, b);
}

std::optional<double> region_contrast(const Volume& sv, std::span<const uint8_t> region, std::array<float, 2> range) {
  if (sv.channels != 1) return 1.0;  // a colour sample is the material itself
  std::vector<float> values;
  for (size_t v = 0; v < region.size(); ++v)
    if (region[v]) values.push_back(sv.data[v]);
  if (values.empty()) return std::nullopt;
  return texture_contrast(values, range[0], range[1]);
}

bool example_alone(const ObjectSpec& o, std::optional<double> contrast, bool scalar_scan, bool has_working_example) {
  using Source = SampleSpec::Source;
  if (!has_working_example || !contrast) return false;
  if (o.sample.source == Source::example) return true;
  return o.sample.source == Source::automatic && !o.by_value_range && scalar_scan &&
         *contrast < kTextureContrastThreshold;
}

Result<SampleSpec::Source> choose_texture_source(const ObjectSpec& o, const Volume& scan_sample, double contrast,
                                                 bool has_example, bool has_working_example) {
  using Source = SampleSpec::Source;
  if (scan_sample.grid.voxel_count() == 0) {  // the scan is smaller than two cubes: only a solid can serve
    if (!has_working_example) return make_error(Errc::bad_input, "the scan is too small for a sample and ");
    return o.sample.source == Source::automatic ? Source::example : o.sample.source;
  }
  if (!has_example || o.sample.source == Source::scan) return Source::scan;
  // A value range bounds its own region's spread, so the contrast says nothing there: an
  // unsegmented volume's material keeps the scan's texture unless the recipe asks otherwise.
  if (o.sample.source == Source::automatic && o.by_value_range) return Source::scan;
  if (o.sample.source == Source::automatic) {
    // A colour sample is the material itself. A scalar scan's structure at a voxel's scale is
    // anatomy (gyri, bone, vessels), not the example's texture: it decides where the example's
    // materials lie (guided), and where the region has none the example alone serves.
    if (!has_working_example || scan_sample.channels != 1) return Source::scan;
    if (contrast < kTextureContrastThreshold) return Source::example;
    const auto& d = scan_sample.grid.dims;
    return std::min({d[0], d[1], d[2]}) >= kMinGuidedSide ? Source::guided : Source::scan;
  }
  if (!has_working_example) return make_error(Errc::bad_input, "no solid from this example: ");
  return o.sample.source;
}

Status make_solid_sample(SampleSpec::Source source, const WorkingExample& working, SharedExample& shared,
                         const Image& example, const Recipe& recipe, const ObjectSpec& o, const VolumeGrid& pack_grid,
                         uint64_t seed, Volume& sample, ObjectWork& w) {
  SolidReport report;
  Result<Volume> solid = make_error(Errc::bad_input, "");
  if (source == SampleSpec::Source::guided) {
    TransferOptions to;
    to.threshold = recipe.settings.threshold;
    to.max_clusters = recipe.settings.max_clusters;
    TransferReport tr;
    const Volume crop = crop_for_solid(sample, solid_side(o.cube_size));
    auto rgb = transfer_from_example(crop, example, to, shared, tr);
    if (!rgb.ok()) return make_error(rgb.error().code, "colour transfer: " + rgb.error().message);
    w.transfer_clusters = int(tr.example.clusters.size());
    solid = example_solid(working, 0, seed, &*rgb, shared, report);
  } else {
    solid = example_solid(working, solid_side(o.cube_size), seed, nullptr, shared, report);
  }
  if (!solid.ok()) return make_error(solid.error().code, "solid texture: " + solid.error().message);
  sample = kBakeObliqueTiling ? turn_for_oblique_tiling(*solid) : std::move(*solid);
  w.report.solid_seconds = report.seconds;
  w.report.example_factor = working.factor;
  w.default_render_scale = solid_render_scale(o.cube_size);
  w.report.example_pixel_mm = effective_render_scale(o, pack_grid, w.default_render_scale) * lookup_unit_mm(pack_grid) /
                              (double(o.cube_size) * working.factor);
  return {};
}

}  // namespace limner::detail
