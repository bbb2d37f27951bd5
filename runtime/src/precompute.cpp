// Gradients and the empty-space brick grid (see precompute.h).
#include "precompute.h"

#include <algorithm>
#include <bitset>
#include <cmath>

namespace limner::rt {

BrickGrid merge_bricks(const BrickGrid& g, const std::array<uint32_t, 3>& volume_dims, uint32_t factor) {
  if (factor <= 1) return g;
  BrickGrid m;
  m.brick = g.brick * factor;
  m.dims = brick_grid_dims(volume_dims, m.brick);
  const size_t count = m.count();
  m.ranges.assign(count, pack::BrickRange{65535, 0});
  m.offsets.assign(count + 1, 0);
  std::vector<uint8_t> merged;
  for (uint32_t z = 0; z < m.dims[2]; ++z)
    for (uint32_t y = 0; y < m.dims[1]; ++y)
      for (uint32_t x = 0; x < m.dims[0]; ++x) {
        const size_t mi = (size_t(z) * m.dims[1] + y) * m.dims[0] + x;
        std::bitset<256> seen;
        for (uint32_t fz = z * factor; fz < std::min((z + 1) * factor, g.dims[2]); ++fz)
          for (uint32_t fy = y * factor; fy < std::min((y + 1) * factor, g.dims[1]); ++fy)
            for (uint32_t fx = x * factor; fx < std::min((x + 1) * factor, g.dims[0]); ++fx) {
              const size_t fi = (size_t(fz) * g.dims[1] + fy) * g.dims[0] + fx;
              m.ranges[mi].value_min = std::min(m.ranges[mi].value_min, g.ranges[fi].value_min);
              m.ranges[mi].value_max = std::max(m.ranges[mi].value_max, g.ranges[fi].value_max);
              for (uint32_t k = g.offsets[fi]; k < g.offsets[fi + 1]; ++k) seen.set(g.objects[k]);
            }
        for (uint32_t o = 1; o < 256; ++o)
          if (seen.test(o)) m.objects.push_back(uint8_t(o));
        m.offsets[mi + 1] = uint32_t(m.objects.size());
      }
  return m;
}

std::vector<uint8_t> compute_skip_distances(const Scene& s, const BrickGrid& b,
                                            const std::vector<ObjectActivity>& objects, const std::vector<float>& tf) {
  const uint32_t N = s.tf_entries, G = s.tf_gradient_bins;
  // Max over gradient bins per (table, entry), so a 2D table is judged by its best gradient.
  std::vector<float> entry_max(size_t(s.tf_tables) * N, 0.0f);
  for (uint32_t t = 0; t < s.tf_tables; ++t)
    for (uint32_t g = 0; g < G; ++g)
      for (uint32_t n = 0; n < N; ++n)
        entry_max[size_t(t) * N + n] = std::max(entry_max[size_t(t) * N + n], tf[(size_t(t) * G + g) * N + n]);
  auto tf_nonzero = [&](uint32_t table, uint16_t vmin, uint16_t vmax) {
    const double scale = double(N - 1) / 65535.0;
    const int lo = std::max(0, int(std::floor(vmin * scale)) - 1);
    const int hi = std::min(int(N) - 1, int(std::ceil(vmax * scale)) + 1);
    for (int n = lo; n <= hi; ++n)
      if (entry_max[size_t(table) * N + n] > 0) return true;
    return false;
  };
  // Runs of the value -> object table: (first entry, last entry, object index + 1).
  struct Run {
    uint32_t first, last;
    uint8_t object;
  };
  std::vector<Run> runs;
  if (s.has_value_objects)
    for (uint32_t n = 0; n < kValueLutSize; ++n) {
      const uint8_t o = s.value_lut[n];
      if (o == 0) continue;
      if (!runs.empty() && runs.back().object == o && runs.back().last + 1 == n)
        runs.back().last = n;
      else
        runs.push_back({n, n, o});
    }

  const size_t count = b.count();
  const uint8_t kFar = 255;
  std::vector<uint8_t> dist(count, kFar);
  for (size_t i = 0; i < count; ++i) {
    bool active = false;
    auto consider = [&](uint8_t object_plus_one) {
      const auto& a = objects[object_plus_one - 1];
      if (a.active && tf_nonzero(a.table, b.ranges[i].value_min, b.ranges[i].value_max)) active = true;
    };
    for (uint32_t k = b.offsets[i]; k < b.offsets[i + 1] && !active; ++k) consider(b.objects[k]);
    if (!active && !runs.empty()) {
      const uint32_t lo = uint32_t(uint64_t(b.ranges[i].value_min) * kValueLutSize / 65536);
      const uint32_t hi =
          std::min<uint32_t>(kValueLutSize - 1, uint32_t(uint64_t(b.ranges[i].value_max) * kValueLutSize / 65536) + 1);
      const uint32_t lo2 = lo > 0 ? lo - 1 : 0;
      for (const Run& r : runs)
        if (r.last >= lo2 && r.first <= hi) {
          consider(r.object);
          if (active) break;
        }
    }
    if (active) dist[i] = 0;
  }
  // Two-pass chamfer with unit weights over the 26-neighbourhood: exact Chebyshev distance.
  const int X = int(b.dims[0]), Y = int(b.dims[1]), Z = int(b.dims[2]);
  auto at = [&](int x, int y, int z) -> uint8_t& { return dist[(size_t(z) * Y + y) * X + x]; };
  auto relax = [&](int x, int y, int z, int sign) {
    uint8_t& d = at(x, y, z);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int order = dz * 9 + dy * 3 + dx;  // neighbours before (sign -1) or after (+1) in raster order
          if (order == 0 || (order < 0) != (sign < 0)) continue;
          const int nx = x + dx, ny = y + dy, nz = z + dz;
          if (nx < 0 || ny < 0 || nz < 0 || nx >= X || ny >= Y || nz >= Z) continue;
          const uint8_t nd = at(nx, ny, nz);
          if (nd < kFar && nd + 1 < d) d = uint8_t(nd + 1);
        }
  };
  for (int z = 0; z < Z; ++z)
    for (int y = 0; y < Y; ++y)
      for (int x = 0; x < X; ++x) relax(x, y, z, -1);
  for (int z = Z - 1; z >= 0; --z)
    for (int y = Y - 1; y >= 0; --y)
      for (int x = X - 1; x >= 0; --x) relax(x, y, z, +1);
  return dist;
}

}  // namespace limner::rt
