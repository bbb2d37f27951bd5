// Histogram matching of the transfer output's channel marginals to the example's. Eq. 3 blends
// the per-cluster maps of Eq. 2 with inverse-distance weights, which pulls every voxel between
// two cluster centres toward a mix of their colours, and the q(D) partition of the source is
// not the one whose areas Eq. 1 matched. Both narrow and distort the output distribution
// (docs/color.md). A monotone map per channel applied after Eq. 3 restores the example's
// marginals and keeps the colour a function of the source value, and keeps the order of the
// voxels within each channel, so the cluster structure (which region gets which colour) stays.
#include "marginals.h"

#include <algorithm>
#include <cmath>

namespace limner::color {
namespace {

// Quantiles at levels (k + 0.5) / knots of one channel of n * 3 samples.
std::vector<float> channel_quantiles(std::span<const float> lab, int channel, int knots) {
  std::vector<float> v(lab.size() / 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = lab[i * 3 + static_cast<size_t>(channel)];
  std::sort(v.begin(), v.end());
  std::vector<float> q(static_cast<size_t>(knots));
  for (int k = 0; k < knots; ++k) {
    const double t = (k + 0.5) / knots * static_cast<double>(v.size()) - 0.5;
    const size_t i = static_cast<size_t>(std::clamp(t, 0.0, static_cast<double>(v.size() - 1)));
    const size_t j = std::min(i + 1, v.size() - 1);
    const double f = std::clamp(t - static_cast<double>(i), 0.0, 1.0);
    q[static_cast<size_t>(k)] = static_cast<float>(v[i] + f * (v[j] - v[i]));
  }
  return q;
}

}  // namespace

Lab MarginalMap::apply(const Lab& c) const {
  Lab out{};
  for (size_t j = 0; j < 3; ++j) {
    const std::vector<float>& x = from[j];
    const std::vector<float>& y = to[j];
    const auto it = std::upper_bound(x.begin(), x.end(), c[j]);
    if (it == x.begin()) {
      out[j] = y.front();
    } else if (it == x.end()) {
      out[j] = y.back();
    } else {
      const size_t hi = static_cast<size_t>(it - x.begin()), lo = hi - 1;
      const float f = (c[j] - x[lo]) / (x[hi] - x[lo]);
      out[j] = y[lo] + f * (y[hi] - y[lo]);
    }
  }
  return out;
}

MarginalMap match_marginals(std::span<const float> output_lab, std::span<const float> example_lab, int knots) {
  MarginalMap map;
  if (output_lab.size() < 3 || example_lab.size() < 3 || knots < 2) return map;
  for (int j = 0; j < 3; ++j) {
    const std::vector<float> from = channel_quantiles(output_lab, j, knots),
                             to = channel_quantiles(example_lab, j, knots);
    auto& x = map.from[static_cast<size_t>(j)];
    auto& y = map.to[static_cast<size_t>(j)];
    for (size_t k = 0; k < from.size();) {
      size_t end = k + 1;
      while (end < from.size() && from[end] == from[k]) ++end;
      x.push_back(from[k]);
      y.push_back(0.5f * (to[(k + end - 1) / 2] + to[(k + end) / 2]));  // the run's median: least W1 error
      k = end;
    }
  }
  return map;
}

}  // namespace limner::color
