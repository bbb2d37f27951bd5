// Sliced Wasserstein-1 distance between two colour distributions in l-alpha-beta.
// Directions: a Fibonacci lattice on the unit sphere (fixed, so the figure is reproducible).
// With `standardise`, each channel is first divided by rgb_a's standard deviation in it.
// Each 1D distance integrates |F_a^-1(t) - F_b^-1(t)| over 1024 quantile levels.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "limner/color_transfer.h"

namespace limner {

double sliced_wasserstein_lab(std::span<const float> rgb_a, std::span<const float> rgb_b, int directions,
                              int max_samples, bool standardise) {
  auto to_lab = [max_samples](std::span<const float> rgb) {
    const size_t n = rgb.size() / 3, m = std::min<size_t>(n, static_cast<size_t>(std::max(1, max_samples)));
    std::vector<float> lab(m * 3);
    for (size_t i = 0; i < m; ++i) {
      const size_t s =
          static_cast<size_t>((static_cast<double>(i) + 0.5) * static_cast<double>(n) / static_cast<double>(m));
      const Lab c = rgb_to_lab({rgb[s * 3], rgb[s * 3 + 1], rgb[s * 3 + 2]});
      lab[i * 3] = c[0], lab[i * 3 + 1] = c[1], lab[i * 3 + 2] = c[2];
    }
    return lab;
  };
  if (rgb_a.size() < 3 || rgb_b.size() < 3 || directions < 1) return 0;
  std::vector<float> a = to_lab(rgb_a), b = to_lab(rgb_b);
  if (standardise) {
    // Divide each channel by the first set's standard deviation, so chroma counts as much as l.
    for (int j = 0; j < 3; ++j) {
      double s = 0, s2 = 0;
      const size_t n = a.size() / 3;
      for (size_t i = 0; i < n; ++i) s += a[i * 3 + j], s2 += double(a[i * 3 + j]) * a[i * 3 + j];
      const double mean = s / n, sd = std::sqrt(std::max(1e-24, s2 / n - mean * mean));
      for (auto* v : {&a, &b})
        for (size_t i = 0; i < v->size() / 3; ++i) (*v)[i * 3 + j] = static_cast<float>((*v)[i * 3 + j] / sd);
    }
  }
  constexpr int kLevels = 1024;
  std::vector<double> per_direction(directions, 0.0);
  tbb::parallel_for(0, directions, [&](int d) {
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    const double z = 1.0 - (d + 0.5) * 2.0 / directions, radius = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double dir[3] = {z, radius * std::cos(golden * d), radius * std::sin(golden * d)};  // l first
    auto project = [&](const std::vector<float>& lab) {
      std::vector<double> p(lab.size() / 3);
      for (size_t i = 0; i < p.size(); ++i)
        p[i] = dir[0] * lab[i * 3] + dir[1] * lab[i * 3 + 1] + dir[2] * lab[i * 3 + 2];
      std::sort(p.begin(), p.end());
      return p;
    };
    const std::vector<double> pa = project(a), pb = project(b);
    double sum = 0;
    for (int q = 0; q < kLevels; ++q) {
      const double t = (q + 0.5) / kLevels;
      sum += std::abs(pa[static_cast<size_t>(t * pa.size())] - pb[static_cast<size_t>(t * pb.size())]);
    }
    per_direction[d] = sum / kLevels;
  });
  double total = 0;
  for (double v : per_direction) total += v;
  return total / directions;
}

}  // namespace limner
