// LABL, GRAD and BRCK: what the player used to derive at every load, made once by the baker.
// Plain threads, not TBB: format/ depends on zstd and xxHash only.
#include "limner/pack_gpu.h"

#include <thread>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstring>

namespace limner {
namespace {

size_t voxel_index(const std::array<uint32_t, 3>& d, uint32_t x, uint32_t y, uint32_t z) {
  return (size_t(z) * d[1] + y) * d[0] + x;
}

// Runs f(i) for i in [0, n) on up to hardware_concurrency threads; each i is independent.
template <class F>
void parallel_for(uint32_t n, F&& f) {
  const uint32_t threads = std::max(1u, std::min(n, std::thread::hardware_concurrency()));
  if (threads <= 1) {
    for (uint32_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::thread> pool;
  for (uint32_t t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (uint32_t i = t; i < n; i += threads) f(i);
    });
  for (auto& th : pool) th.join();
}

uint8_t encode_unit(float c) { return uint8_t(std::clamp(std::lround((c * 0.5f + 0.5f) * 255.0f), 0l, 255l)); }

}  // namespace

std::vector<uint16_t> normalised_values(const StoredVolume& v) {
  const size_t n = v.voxel_count();
  std::vector<uint16_t> out(n);
  const double lo = v.value_min;
  const double hi = v.value_max > v.value_min ? double(v.value_max) : lo + 1;
  const double scale = 65535.0 / (hi - lo);
  const double offset = v.value_offset;  // integer types only: f32 packs have 0
  auto norm = [&](double x) { return uint16_t(std::clamp((x + offset - lo) * scale + 0.5, 0.0, 65535.0)); };
  const std::byte* src = v.bytes.data();
  if (v.element_type == pack::kElemU8) {
    uint16_t table[256];
    for (int i = 0; i < 256; ++i) table[i] = norm(i);
    for (size_t i = 0; i < n; ++i) out[i] = table[uint8_t(src[i])];
  } else if (v.element_type == pack::kElemU16) {
    for (size_t i = 0; i < n; ++i) {
      uint16_t x;
      std::memcpy(&x, src + 2 * i, 2);
      out[i] = norm(x);
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      float x;
      std::memcpy(&x, src + 4 * i, 4);
      out[i] = std::isfinite(x) ? norm(x) : 0;
    }
  }
  return out;
}

Gradients compute_gradients(std::span<const uint16_t> norm, const std::array<uint32_t, 3>& d,
                            const std::array<float, 3>& spacing) {
  const uint32_t X = d[0], Y = d[1], Z = d[2];
  Gradients g;
  g.texels.resize(size_t(X) * Y * Z * 4);
  const float inv = 1.0f / 65535.0f;
  const float wx = 1.0f / spacing[0], wy = 1.0f / spacing[1], wz = 1.0f / spacing[2];
  auto v = [&](uint32_t x, uint32_t y, uint32_t z) { return float(norm[voxel_index(d, x, y, z)]) * inv; };
  std::vector<float> slice_max(Z, 0.0f);
  parallel_for(Z, [&](uint32_t z) {
    const uint32_t z0 = z > 0 ? z - 1 : z, z1 = z + 1 < Z ? z + 1 : z;
    for (uint32_t y = 0; y < Y; ++y) {
      const uint32_t y0 = y > 0 ? y - 1 : y, y1 = y + 1 < Y ? y + 1 : y;
      for (uint32_t x = 0; x < X; ++x) {
        const uint32_t x0 = x > 0 ? x - 1 : x, x1 = x + 1 < X ? x + 1 : x;
        // Per voxel (the unit of OTFN gradient bins); the direction is taken in world space.
        const float gx = x1 > x0 ? (v(x1, y, z) - v(x0, y, z)) / float(x1 - x0) : 0.0f;
        const float gy = y1 > y0 ? (v(x, y1, z) - v(x, y0, z)) / float(y1 - y0) : 0.0f;
        const float gz = z1 > z0 ? (v(x, y, z1) - v(x, y, z0)) / float(z1 - z0) : 0.0f;
        const float m = std::sqrt(gx * gx + gy * gy + gz * gz);
        slice_max[z] = std::max(slice_max[z], m);
        const float ux = gx * wx, uy = gy * wy, uz = gz * wz;
        const float wm = std::sqrt(ux * ux + uy * uy + uz * uz);
        const float im = wm > 0 ? 1.0f / wm : 0.0f;
        uint8_t* o = &g.texels[voxel_index(d, x, y, z) * 4];
        o[0] = encode_unit(ux * im);
        o[1] = encode_unit(uy * im);
        o[2] = encode_unit(uz * im);
        o[3] = uint8_t(std::clamp(std::lround(std::min(m, 1.0f) * 255.0f), 0l, 255l));
      }
    }
  });
  if (Z > 0) g.max_magnitude = *std::max_element(slice_max.begin(), slice_max.end());
  return g;
}

BrickGrid compute_bricks(std::span<const uint16_t> norm, std::span<const uint8_t> labels,
                         const std::array<uint32_t, 3>& d, uint32_t brick) {
  BrickGrid b;
  b.brick = brick;
  b.dims = brick_grid_dims(d, brick);
  const size_t count = b.count();
  b.ranges.assign(count, pack::BrickRange{65535, 0});
  std::vector<std::vector<uint8_t>> present(count);
  parallel_for(b.dims[2], [&](uint32_t bz) {
    for (uint32_t by = 0; by < b.dims[1]; ++by)
      for (uint32_t bx = 0; bx < b.dims[0]; ++bx) {
        const size_t bi = (size_t(bz) * b.dims[1] + by) * b.dims[0] + bx;
        const uint32_t lo[3] = {bx * brick, by * brick, bz * brick};
        uint32_t a[3], e[3];  // the brick and the one-voxel reach of trilinear filtering, clamped
        for (int i = 0; i < 3; ++i) {
          a[i] = lo[i] > 0 ? lo[i] - 1 : 0;
          e[i] = std::min(lo[i] + brick + 1, d[i]);  // exclusive
        }
        uint16_t mn = 65535, mx = 0;
        std::bitset<256> seen;
        for (uint32_t z = a[2]; z < e[2]; ++z)
          for (uint32_t y = a[1]; y < e[1]; ++y) {
            const size_t row = voxel_index(d, 0, y, z);
            for (uint32_t x = a[0]; x < e[0]; ++x) {
              const uint16_t v = norm[row + x];
              mn = std::min(mn, v);
              mx = std::max(mx, v);
              if (!labels.empty()) seen.set(labels[row + x]);
            }
          }
        b.ranges[bi] = {mn, mx};
        for (uint32_t o = 1; o < 256; ++o)
          if (seen.test(o)) present[bi].push_back(uint8_t(o));
      }
  });
  b.offsets.assign(count + 1, 0);
  for (size_t i = 0; i < count; ++i) b.offsets[i + 1] = b.offsets[i] + uint32_t(present[i].size());
  b.objects.reserve(b.offsets[count]);
  for (const auto& p : present) b.objects.insert(b.objects.end(), p.begin(), p.end());
  return b;
}

}  // namespace limner
