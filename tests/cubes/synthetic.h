// Synthetic samples for the cube tests.
#pragma once

#include <cmath>

#include "limner/tiling.h"
#include "limner/volume.h"

namespace limner::test {

// A smooth RGB (or scalar) field: a few sines of random directions and phases, values in [0,1].
inline Volume smooth_field(int n, int channels, uint64_t seed, double frequency = 0.35) {
  Volume v;
  v.grid.dims = {n, n, n};
  v.channels = channels;
  v.data.resize(size_t(n) * n * n * channels);
  SplitMix64 g(seed);
  struct Wave {
    double k[3], phase;
  };
  Wave waves[3][4];
  for (auto& ch : waves)
    for (auto& w : ch) {
      for (double& k : w.k) k = (g.unit() * 2 - 1) * frequency;
      w.phase = g.unit() * 6.283;
    }
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (int c = 0; c < channels; ++c) {
          double s = 0;
          for (const Wave& w : waves[c]) s += std::sin(w.k[0] * x + w.k[1] * y + w.k[2] * z + w.phase);
          v.data[(size_t((z * n + y) * n + x)) * channels + c] = float(0.5 + s / 8.0);
        }
  return v;
}

}  // namespace limner::test
