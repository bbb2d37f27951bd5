// Automatic sample selection (paper section 5): among the near-largest boxes inside an object's
// region, the one whose luminance statistics are closest to the example's.
#include <algorithm>
#include <cmath>

#include "limner/pipeline.h"

namespace limner {

TextureStats stats_of_values(std::span<const float> values) {
  TextureStats s;
  if (values.empty()) return s;
  double sum = 0, sum2 = 0;
  for (float v : values) {
    const double c = std::clamp<double>(v, 0.0, 1.0);
    sum += c, sum2 += c * c;
    s.histogram[std::min<size_t>(s.histogram.size() - 1, size_t(c * double(s.histogram.size())))] += 1;
  }
  const double n = double(values.size());
  s.mean = sum / n;
  s.sigma = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  for (double& h : s.histogram) h /= n;
  return s;
}

TextureStats stats_of_box(const Volume& volume, const Box& box, float lo, float hi) {
  std::vector<float> values;
  values.reserve(size_t(box.voxel_count()));
  const float scale = hi > lo ? 1.0f / (hi - lo) : 0.0f;
  const auto& g = volume.grid;
  for (int64_t z = box.origin[2]; z < box.origin[2] + box.size[2]; ++z)
    for (int64_t y = box.origin[1]; y < box.origin[1] + box.size[1]; ++y)
      for (int64_t x = box.origin[0]; x < box.origin[0] + box.size[0]; ++x)
        values.push_back((volume.data[size_t(g.index(x, y, z) * volume.channels)] - lo) * scale);
  return stats_of_values(values);
}

TextureStats stats_of_image(const Image& image) {
  std::vector<float> luma;
  const size_t n = size_t(image.width) * size_t(image.height);
  luma.reserve(n);
  for (size_t i = 0; i < n && 3 * i + 2 < image.rgb.size(); ++i) {
    if (!image.mask.empty() && !image.mask[i]) continue;
    const float* p = &image.rgb[3 * i];
    luma.push_back(0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]);
  }
  return stats_of_values(luma);
}

double stats_distance(const TextureStats& a, const TextureStats& b) {
  double l1 = 0;
  for (size_t i = 0; i < a.histogram.size(); ++i) l1 += std::abs(a.histogram[i] - b.histogram[i]);
  return std::abs(a.mean - b.mean) + std::abs(a.sigma - b.sigma) + 0.5 * l1;
}

size_t pick_box_by_stats(const Volume& volume, std::span<const Box> candidates, float lo, float hi,
                         const TextureStats* target) {
  if (!target || candidates.size() <= 1) return 0;
  size_t best = 0;
  double best_d = 1e300;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double d = stats_distance(stats_of_box(volume, candidates[i], lo, hi), *target);
    if (d < best_d) best_d = d, best = i;  // ties keep the larger (earlier) box
  }
  return best;
}

}  // namespace limner
