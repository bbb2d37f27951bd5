// Gradients and the empty-space brick grid (see precompute.h).
#include "precompute.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <thread>

namespace limner::rt {
namespace {

// Runs f(z) for z in [0, n) on up to hardware_concurrency threads; each z is independent.
template <class F>
void parallel_slices(uint32_t n, F&& f) {
  const uint32_t threads = std::max(1u, std::min(n, std::thread::hardware_concurrency()));
  if (threads <= 1) {
    for (uint32_t z = 0; z < n; ++z) f(z);
    return;
  }
  std::vector<std::thread> pool;
  for (uint32_t t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (uint32_t z = t; z < n; z += threads) f(z);
    });
  for (auto& th : pool) th.join();
}

}  // namespace

std::vector<uint8_t> compute_gradients(const Scene& s, float* max_magnitude) {
  const uint32_t X = s.dims[0], Y = s.dims[1], Z = s.dims[2];
  std::vector<uint8_t> out(s.voxel_count() * 4);
  const float inv = 1.0f / 65535.0f;
  const float wx = 1.0f / s.spacing[0], wy = 1.0f / s.spacing[1], wz = 1.0f / s.spacing[2];
  auto v = [&](uint32_t x, uint32_t y, uint32_t z) { return float(s.volume_norm[s.index(x, y, z)]) * inv; };
  auto enc = [](float c) { return uint8_t(std::clamp(std::lround((c * 0.5f + 0.5f) * 255.0f), 0l, 255l)); };
  std::vector<float> slice_max(Z, 0.0f);
  parallel_slices(Z, [&](uint32_t z) {
    const uint32_t z0 = z > 0 ? z - 1 : z, z1 = z + 1 < Z ? z + 1 : z;
    for (uint32_t y = 0; y < Y; ++y) {
      const uint32_t y0 = y > 0 ? y - 1 : y, y1 = y + 1 < Y ? y + 1 : y;
      for (uint32_t x = 0; x < X; ++x) {
        const uint32_t x0 = x > 0 ? x - 1 : x, x1 = x + 1 < X ? x + 1 : x;
        // Per voxel (the SPEC's gradient-bin unit); the direction is taken in world space.
        const float gx = x1 > x0 ? (v(x1, y, z) - v(x0, y, z)) / float(x1 - x0) : 0.0f;
        const float gy = y1 > y0 ? (v(x, y1, z) - v(x, y0, z)) / float(y1 - y0) : 0.0f;
        const float gz = z1 > z0 ? (v(x, y, z1) - v(x, y, z0)) / float(z1 - z0) : 0.0f;
        const float m = std::sqrt(gx * gx + gy * gy + gz * gz);
        slice_max[z] = std::max(slice_max[z], m);
        const float ux = gx * wx, uy = gy * wy, uz = gz * wz;
        const float wm = std::sqrt(ux * ux + uy * uy + uz * uz);
        const float im = wm > 0 ? 1.0f / wm : 0.0f;
        uint8_t* o = &out[s.index(x, y, z) * 4];
        o[0] = enc(ux * im);
        o[1] = enc(uy * im);
        o[2] = enc(uz * im);
        o[3] = uint8_t(std::clamp(std::lround(std::min(m, 1.0f) * 255.0f), 0l, 255l));
      }
    }
  });
  if (max_magnitude) *max_magnitude = *std::max_element(slice_max.begin(), slice_max.end());
  return out;
}

BrickGrid build_bricks(const Scene& s, uint32_t brick) {
  BrickGrid b;
  b.brick = brick;
  for (int i = 0; i < 3; ++i) b.dims[i] = (s.dims[i] + brick - 1) / brick;
  const size_t count = b.count();
  b.vmin.assign(count, 65535);
  b.vmax.assign(count, 0);
  std::vector<std::vector<uint8_t>> present(count);
  const bool has_labels = !s.labels.empty();
  parallel_slices(b.dims[2], [&](uint32_t bz) {
    for (uint32_t by = 0; by < b.dims[1]; ++by)
      for (uint32_t bx = 0; bx < b.dims[0]; ++bx) {
        const size_t bi = (size_t(bz) * b.dims[1] + by) * b.dims[0] + bx;
        const uint32_t lo[3] = {bx * brick, by * brick, bz * brick};
        uint32_t a[3], e[3];
        for (int i = 0; i < 3; ++i) {
          a[i] = lo[i] > 0 ? lo[i] - 1 : 0;
          e[i] = std::min(lo[i] + brick + 1, s.dims[i]);  // exclusive
        }
        uint16_t mn = 65535, mx = 0;
        std::bitset<256> seen;
        for (uint32_t z = a[2]; z < e[2]; ++z)
          for (uint32_t y = a[1]; y < e[1]; ++y) {
            const size_t row = s.index(0, y, z);
            for (uint32_t x = a[0]; x < e[0]; ++x) {
              const uint16_t v = s.volume_norm[row + x];
              mn = std::min(mn, v);
              mx = std::max(mx, v);
              if (has_labels) seen.set(s.labels[row + x]);
            }
          }
        b.vmin[bi] = mn;
        b.vmax[bi] = mx;
        for (uint32_t o = 1; o < 256; ++o)
          if (seen.test(o)) present[bi].push_back(uint8_t(o));
      }
  });
  b.object_offsets.resize(count + 1, 0);
  for (size_t i = 0; i < count; ++i) b.object_offsets[i + 1] = b.object_offsets[i] + uint32_t(present[i].size());
  b.objects.reserve(b.object_offsets[count]);
  for (auto& p : present) b.objects.insert(b.objects.end(), p.begin(), p.end());
  return b;
}

std::vector<uint8_t> compute_skip_distances(const Scene& s, const BrickGrid& b,
                                            const std::vector<ObjectActivity>& objects,
                                            const std::vector<float>& tf) {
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
  struct Run { uint32_t first, last; uint8_t object; };
  std::vector<Run> runs;
  if (s.has_value_objects)
    for (uint32_t n = 0; n < kValueLutSize; ++n) {
      const uint8_t o = s.value_lut[n];
      if (o == 0) continue;
      if (!runs.empty() && runs.back().object == o && runs.back().last + 1 == n) runs.back().last = n;
      else runs.push_back({n, n, o});
    }

  const size_t count = b.count();
  const uint8_t kFar = 255;
  std::vector<uint8_t> dist(count, kFar);
  for (size_t i = 0; i < count; ++i) {
    bool active = false;
    auto consider = [&](uint8_t object_plus_one) {
      const auto& a = objects[object_plus_one - 1];
      if (a.active && tf_nonzero(a.table, b.vmin[i], b.vmax[i])) active = true;
    };
    for (uint32_t k = b.object_offsets[i]; k < b.object_offsets[i + 1] && !active; ++k) consider(b.objects[k]);
    if (!active && !runs.empty()) {
      const uint32_t lo = uint32_t(uint64_t(b.vmin[i]) * kValueLutSize / 65536);
      const uint32_t hi = std::min<uint32_t>(kValueLutSize - 1, uint32_t(uint64_t(b.vmax[i]) * kValueLutSize / 65536) + 1);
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
