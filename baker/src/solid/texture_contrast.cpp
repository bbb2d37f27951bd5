// Does a scan region carry texture of its own? Its spread over the scan's robust range.
#include <algorithm>
#include <cmath>
#include <vector>

#include "limner/solid.h"

namespace limner {

std::array<float, 2> robust_range(std::span<const float> values) {
  std::vector<float> v;
  v.reserve(values.size() / 8 + 1);
  for (size_t i = 0; i < values.size(); i += 8)
    if (std::isfinite(values[i])) v.push_back(values[i]);
  if (v.empty()) return {0, 0};
  auto at = [&](double q) {
    auto k = v.begin() + ptrdiff_t(q * double(v.size() - 1));
    std::nth_element(v.begin(), k, v.end());
    return *k;
  };
  const float lo = at(0.01), hi = at(0.99);
  return {lo, hi};
}

double texture_contrast(std::span<const float> region_values, float range_lo, float range_hi) {
  RegionMoments m;
  for (float x : region_values) m.add(x);
  return texture_contrast_from(m, range_lo, range_hi);
}

double texture_contrast_from(const RegionMoments& moments, float range_lo, float range_hi) {
  if (moments.count == 0 || !(range_hi > range_lo)) return 0;
  const double n = double(moments.count), m = moments.sum / n;
  const double variance = std::max(0.0, moments.sum2 / n - m * m);
  return std::sqrt(variance) / double(range_hi - range_lo);
}

}  // namespace limner
