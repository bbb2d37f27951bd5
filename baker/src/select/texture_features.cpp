// Texture features for sample selection: intensity and spatial statistics of a volume box, a
// region or a 2D example, all on values in [0,1] and defined so that they add over voxel sets.
#include <algorithm>
#include <cmath>

#include "limner/sample_select.h"

namespace limner {
namespace {

constexpr int kLag = 4;                      // the contrast lag, voxels
const double kSlice = std::sqrt(2.0 / 3.0);  // 3D gradient to the in-plane scale

// Gradient bin b holds g in [0.5 (b/8)^2, 0.5 ((b+1)/8)^2): fine steps where textures are.
constexpr std::array<double, 7> kGradientEdges = {0.5 / 64,  2.0 / 64,  4.5 / 64, 8.0 / 64,
                                                  12.5 / 64, 18.0 / 64, 24.5 / 64};

void add_sample(double v, double g, double c, FeatureSums& s) {
  s.count += 1, s.value += v, s.value2 += v * v, s.gradient += g, s.contrast += c;
  s.histogram[std::min<size_t>(15, size_t(std::clamp(v, 0.0, 1.0) * 16.0))] += 1;
  size_t b = 0;
  while (b < kGradientEdges.size() && g >= kGradientEdges[b]) ++b;
  s.gradient_histogram[b] += 1;
}

double luma(const float* rgb) { return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]; }

}  // namespace

TextureFeatures FeatureSums::features() const {
  TextureFeatures f;
  if (count <= 0) return f;
  f.mean = value / count;
  f.sigma = std::sqrt(std::max(0.0, value2 / count - f.mean * f.mean));
  f.gradient = gradient / count;
  f.contrast = contrast / count;
  for (size_t i = 0; i < histogram.size(); ++i) f.histogram[i] = histogram[i] / count;
  for (size_t i = 0; i < gradient_histogram.size(); ++i) f.gradient_histogram[i] = gradient_histogram[i] / count;
  return f;
}

// Forward differences (0 at the far faces); contrast over the axes that reach kLag further.
// Row by row, so that the y and z neighbours' bounds are tested once per row.
void FeatureField::accumulate_row(int64_t x0, int64_t x1, int64_t y, int64_t z, FeatureSums& sums,
                                  const uint8_t* only) const {
  const int64_t sy = dims[0], sz = dims[0] * dims[1];
  const float* row = values.data() + (z * sz + y * sy);
  const bool gy = y + 1 < dims[1], gz = z + 1 < dims[2], cy = y + kLag < dims[1], cz = z + kLag < dims[2];
  for (int64_t x = x0; x < x1; ++x) {
    if (only && !only[x]) continue;
    const float* p = row + x;
    const double v = *p;
    const double dx = x + 1 < dims[0] ? p[1] - v : 0.0, dy = gy ? p[sy] - v : 0.0, dz = gz ? p[sz] - v : 0.0;
    double c = 0;
    int lags = 0;
    if (x + kLag < dims[0]) c += std::abs(p[kLag] - v), ++lags;
    if (cy) c += std::abs(p[kLag * sy] - v), ++lags;
    if (cz) c += std::abs(p[kLag * sz] - v), ++lags;
    add_sample(v, kSlice * std::sqrt(dx * dx + dy * dy + dz * dz), lags ? c / lags : 0.0, sums);
  }
}

FeatureField feature_field(const Volume& volume, float lo, float hi) {
  FeatureField f;
  f.dims = volume.grid.dims;
  const size_t n = size_t(volume.grid.voxel_count());
  f.values.resize(n);
  if (volume.channels == 3) {
    for (size_t i = 0; i < n; ++i) f.values[i] = float(luma(&volume.data[3 * i]));
  } else {
    const float scale = hi > lo ? 1.0f / (hi - lo) : 0.0f;
    for (size_t i = 0; i < n; ++i) f.values[i] = (volume.data[i * size_t(volume.channels)] - lo) * scale;
  }
  return f;
}

TextureFeatures features_of_box(const FeatureField& field, const Box& box) {
  FeatureSums s;
  for (int64_t z = box.origin[2]; z < box.origin[2] + box.size[2]; ++z)
    for (int64_t y = box.origin[1]; y < box.origin[1] + box.size[1]; ++y)
      field.accumulate_row(box.origin[0], box.origin[0] + box.size[0], y, z, s);
  return s.features();
}

TextureFeatures features_of_region(const FeatureField& field, std::span<const uint8_t> region) {
  FeatureSums s;
  const auto [X, Y, Z] = field.dims;
  for (int64_t z = 0; z < Z; ++z)
    for (int64_t y = 0; y < Y; ++y) field.accumulate_row(0, X, y, z, s, region.data() + (z * Y + y) * X);
  return s.features();
}

// The same features in 2D: neighbours outside the image or the mask count as absent.
TextureFeatures features_of_image(const Image& image) {
  const int64_t W = image.width, H = image.height;
  FeatureSums s;
  if (image.rgb.size() < size_t(W * H * 3)) return s.features();
  auto inside = [&](int64_t x, int64_t y) {
    return x < W && y < H && (image.mask.empty() || image.mask[size_t(y * W + x)]);
  };
  auto at = [&](int64_t x, int64_t y) { return luma(&image.rgb[size_t(y * W + x) * 3]); };
  for (int64_t y = 0; y < H; ++y)
    for (int64_t x = 0; x < W; ++x) {
      if (!inside(x, y)) continue;
      const double v = at(x, y);
      const double dx = inside(x + 1, y) ? at(x + 1, y) - v : 0.0, dy = inside(x, y + 1) ? at(x, y + 1) - v : 0.0;
      double c = 0;
      int lags = 0;
      if (inside(x + kLag, y)) c += std::abs(at(x + kLag, y) - v), ++lags;
      if (inside(x, y + kLag)) c += std::abs(at(x, y + kLag) - v), ++lags;
      add_sample(v, std::sqrt(dx * dx + dy * dy), lags ? c / lags : 0.0, s);
    }
  return s.features();
}

double feature_distance(const TextureFeatures& a, const TextureFeatures& b) {
  double hv = 0, hg = 0;
  for (size_t i = 0; i < a.histogram.size(); ++i) hv += std::abs(a.histogram[i] - b.histogram[i]);
  for (size_t i = 0; i < a.gradient_histogram.size(); ++i)
    hg += std::abs(a.gradient_histogram[i] - b.gradient_histogram[i]);
  const double intensity = std::abs(a.mean - b.mean) + std::abs(a.sigma - b.sigma) + 0.5 * hv;
  const double spatial = 0.5 * hg + 2 * std::abs(a.gradient - b.gradient) + 2 * std::abs(a.contrast - b.contrast);
  return intensity + spatial;
}

}  // namespace limner
