// BNDY boundary field (format/SPEC.md "BNDY"): margins of Gaussian-smoothed object indicators,
// a per-object bias fitted so the renderer's lookup keeps every object's volume, quantised.
#include "limner/boundary_field.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "limner/boundary_lookup.h"

namespace limner {
namespace {

constexpr float kMarginScale = 2.0f;  // stored margin q means q / 127 * scale (only ratios matter)
constexpr int kObjects = 256;

uint8_t quantise(float m) {
  return uint8_t(std::clamp(int(std::lround(m / kMarginScale * 127.0f)), 1, int(pack::kBoundaryMarginMask)));
}

struct Grid {
  int nx, ny, nz;
  size_t at(int x, int y, int z) const { return (size_t(z) * size_t(ny) + size_t(y)) * size_t(nx) + size_t(x); }
  size_t clamped(int x, int y, int z) const {
    return at(std::clamp(x, 0, nx - 1), std::clamp(y, 0, ny - 1), std::clamp(z, 0, nz - 1));
  }
  size_t count() const { return size_t(nx) * size_t(ny) * size_t(nz); }
};

// Separable running min or max over a (2r + 1)^3 box, clamped at the faces. Each pass combines
// whole rows (x: the row shifted; y, z: neighbouring rows), which vectorises.
std::vector<uint8_t> box_extreme(const Grid& g, std::span<const uint8_t> in, int r, bool take_max) {
  std::vector<uint8_t> a(in.begin(), in.end()), b(a.size());
  const size_t nx = size_t(g.nx);
  auto combine = [take_max](uint8_t* out, const uint8_t* row, size_t n) {
    if (take_max)
      for (size_t x = 0; x < n; ++x) out[x] = std::max(out[x], row[x]);
    else
      for (size_t x = 0; x < n; ++x) out[x] = std::min(out[x], row[x]);
  };
  for (int axis = 0; axis < 3; ++axis) {
    tbb::parallel_for(0, g.nz, [&](int z) {
      for (int y = 0; y < g.ny; ++y) {
        uint8_t* out = b.data() + g.at(0, y, z);
        if (axis == 0) {
          const uint8_t* row = a.data() + g.at(0, y, z);
          std::copy_n(row, nx, out);
          for (int d = 1; d <= r && size_t(d) < nx; ++d) {
            combine(out, row + d, nx - size_t(d));  // x + d
            combine(out + d, row, nx - size_t(d));  // x - d
          }
          continue;
        }
        const int c = axis == 1 ? y : z, n = axis == 1 ? g.ny : g.nz;
        std::copy_n(a.data() + g.at(0, y, z), nx, out);
        for (int d = std::max(0, c - r); d <= std::min(n - 1, c + r); ++d)
          if (d != c) combine(out, a.data() + (axis == 1 ? g.at(0, d, z) : g.at(0, y, d)), nx);
      }
    });
    std::swap(a, b);
  }
  return a;
}

// Margin g_L - max_{c != L} g_c of the smoothed indicators at every voxel (1 where the box holds
// one object only), handed to store(voxel, margin).
template <class Store>
void smoothed_margins(const Grid& g, std::span<const uint8_t> objects, float sigma, Store store) {
  const int r = std::clamp(int(std::ceil(2.5f * sigma)), 1, 3);
  std::vector<float> w(size_t(2 * r + 1));
  float sum = 0;
  for (int d = -r; d <= r; ++d) sum += w[size_t(d + r)] = std::exp(-0.5f * float(d * d) / (sigma * sigma));
  for (float& v : w) v /= sum;
  const std::vector<uint8_t> lo = box_extreme(g, objects, r, false), hi = box_extreme(g, objects, r, true);
  // The box's taps, dz slowest: weight (products in the order a per-tap loop would take them)
  // and offset, for voxels whose box lies inside the grid.
  const int side = 2 * r + 1, taps = side * side * side;
  std::vector<float> tap_weight(static_cast<size_t>(taps));
  std::vector<ptrdiff_t> tap_offset(static_cast<size_t>(taps));
  for (int dz = -r, t = 0; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx, ++t) {
        tap_weight[size_t(t)] = w[size_t(dx + r)] * w[size_t(dy + r)] * w[size_t(dz + r)];
        tap_offset[size_t(t)] = (ptrdiff_t(dz) * g.ny + dy) * g.nx + dx;
      }
  tbb::parallel_for(0, g.nz, [&](int z) {
    float acc[kObjects] = {};
    uint8_t touched[kObjects];
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t i = g.at(x, y, z);
        if (lo[i] == hi[i]) {
          store(i, 1.0f);
          continue;
        }
        int count = 0;
        auto add = [&](uint8_t o, float weight) {
          if (acc[o] == 0) touched[count++] = o;
          acc[o] += weight;
        };
        const bool inside = x >= r && y >= r && z >= r && x + r < g.nx && y + r < g.ny && z + r < g.nz;
        if (inside) {
          const uint8_t* centre = objects.data() + i;
          // Most boxes hold two objects, the box's min and max: their two sums, each in tap order
          // (adding 0 leaves a sum as it was), without the general bookkeeping.
          const uint8_t a = lo[i], b = hi[i];
          float sum_a = 0, sum_b = 0;
          int either = 0;
          for (int t = 0; t < taps; ++t) {
            const uint8_t o = centre[tap_offset[size_t(t)]];
            const float weight = tap_weight[size_t(t)];
            sum_a += o == a ? weight : 0.0f;
            sum_b += o == b ? weight : 0.0f;
            either += o == a || o == b;
          }
          if (either == taps) {
            const uint8_t own = objects[i];
            store(i, own == a ? sum_a - sum_b : sum_b - sum_a);
            continue;
          }
          for (int t = 0; t < taps; ++t) add(centre[tap_offset[size_t(t)]], tap_weight[size_t(t)]);
        } else {
          for (int dz = -r, t = 0; dz <= r; ++dz)
            for (int dy = -r; dy <= r; ++dy)
              for (int dx = -r; dx <= r; ++dx, ++t)
                add(objects[g.clamped(x + dx, y + dy, z + dz)], tap_weight[size_t(t)]);
        }
        const uint8_t own = objects[i];
        float other = 0;
        for (int k = 0; k < count; ++k)
          if (touched[k] != own) other = std::max(other, acc[touched[k]]);
        store(i, acc[own] - other);
        for (int k = 0; k < count; ++k) acc[touched[k]] = 0;
      }
  });
}

// Each voxel's box holds kPoints^3 measuring points at (k + 1/2) / kPoints; 4 per axis resolve a
// 1-voxel rod's rounded cross-section. Point k of axis a lies in the cell from voxel centre
// v - 1 to v (k < kPoints / 2) or from v to v + 1, at fraction f of that cell.
constexpr int kPoints = 4;
constexpr int kPoints3 = kPoints * kPoints * kPoints;
constexpr int kForeign = 3;  // objects other than the voxel's own that may win points in its box

struct Occupancy {
  uint8_t own = 0;  // points won by the voxel's own object
  uint8_t foreign_count = 0;
  uint8_t foreign[kForeign] = {};
  uint8_t won[kForeign] = {};
  int won_by(uint8_t object) const {
    for (int k = 0; k < foreign_count; ++k)
      if (foreign[k] == object) return won[k];
    return 0;
  }
};

struct Field {
  const Grid& g;
  std::span<const uint8_t> objects;
  std::vector<uint8_t> stored;       // per voxel: the margin as the pack stores it, bias included
  std::vector<float> active_margin;  // per active voxel: smoothed, unbiased (the others' is stored)
  std::vector<float> bias;           // per active voxel (the others' is 0)
  std::vector<int32_t> active;       // voxels with another object among their 26 neighbours
  std::vector<int32_t> slot;         // voxel -> index in active, or -1

  float stored_margin(size_t i) const { return float(stored[i]); }
  void store_active() {
    tbb::parallel_for(size_t(0), active.size(),
                      [&](size_t k) { stored[size_t(active[k])] = quantise(active_margin[k] + bias[k]); });
  }
};

// The trilinear weights of the 8 cell corners at each measuring point of each octant of a voxel's
// box: the same for every voxel, so computed once.
struct PointWeights {
  float w[8][kPoints3 / 8][8];  // [octant][point in the octant's cell][corner]
};
const PointWeights& point_weights() {
  static const PointWeights table = [] {
    PointWeights p{};
    constexpr int kHalf = kPoints / 2;
    for (int octant = 0; octant < 8; ++octant)
      for (int k = 0; k < kHalf * kHalf * kHalf; ++k) {
        float t[3];
        const int kk[3] = {k % kHalf, (k / kHalf) % kHalf, k / (kHalf * kHalf)};
        for (int a = 0; a < 3; ++a) {
          const int local = ((octant >> a) & 1) ? kk[a] : kk[a] + kHalf;  // index within the cell
          t[a] = (float(local) + 0.5f) / kPoints;
        }
        for (int c = 0; c < 8; ++c)
          p.w[octant][k][c] =
              ((c & 1) ? t[0] : 1 - t[0]) * (((c >> 1) & 1) ? t[1] : 1 - t[1]) * ((c >> 2) ? t[2] : 1 - t[2]);
      }
    return p;
  }();
  return table;
}

// Who wins each measuring point in voxel v's box, with the margins as the pack stores them.
Occupancy occupancy(const Field& f, int x, int y, int z) {
  const Grid& g = f.g;
  const uint8_t own = f.objects[g.at(x, y, z)];
  // The 3 x 3 x 3 voxels around v (clamped at the faces), each read and quantised once.
  uint8_t o27[27];
  float m27[27];
  for (int dz = 0; dz < 3; ++dz)
    for (int dy = 0; dy < 3; ++dy)
      for (int dx = 0; dx < 3; ++dx) {
        const size_t i = g.clamped(x - 1 + dx, y - 1 + dy, z - 1 + dz);
        o27[(dz * 3 + dy) * 3 + dx] = f.objects[i];
        m27[(dz * 3 + dy) * 3 + dx] = f.stored_margin(i);
      }
  const PointWeights& weights = point_weights();
  Occupancy occ;
  for (int octant = 0; octant < 8; ++octant) {
    const int b[3] = {octant & 1, (octant >> 1) & 1, octant >> 2};  // the cell's low corner in the 3^3 block
    uint8_t o[8];
    float m[8], signed_own[8];  // with two objects, the winner is the sign of sum w * signed_own
    bool one = true;
    int objects_seen = 1;
    uint8_t other = own;
    for (int c = 0; c < 8; ++c) {
      const int n = ((b[2] + (c >> 2)) * 3 + b[1] + ((c >> 1) & 1)) * 3 + b[0] + (c & 1);
      o[c] = o27[n];
      m[c] = m27[n];
      one = one && o[c] == own;
      signed_own[c] = o[c] == own ? m[c] : -m[c];
      if (o[c] != own && o[c] != other) other = o[c], ++objects_seen;
    }
    const bool two = objects_seen == 2;
    constexpr int kHalf = kPoints / 2;
    if (one) {
      occ.own = uint8_t(occ.own + kHalf * kHalf * kHalf);
      continue;
    }
    for (int k = 0; k < kHalf * kHalf * kHalf; ++k) {
      const float* w = weights.w[octant][k];
      uint8_t winner;
      if (two) {  // boundary_winner's rule for two objects; ties go to the earliest corner's object
        float score = 0;
        for (int c = 0; c < 8; ++c) score += w[c] * signed_own[c];
        winner = score > 0 || (score == 0 && o[0] == own) ? own : other;
      } else {
        winner = pack::boundary_winner(o, m, w);
      }
      if (winner == own) {
        ++occ.own;
        continue;
      }
      int j = 0;
      while (j < occ.foreign_count && occ.foreign[j] != winner) ++j;
      if (j == occ.foreign_count && j < kForeign) occ.foreign[occ.foreign_count++] = winner;
      if (j < occ.foreign_count) ++occ.won[j];
    }
  }
  return occ;
}

std::vector<Occupancy> all_occupancies(const Field& f) {
  std::vector<Occupancy> occ(f.active.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, f.active.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const int32_t v = f.active[k];
      const int x = v % f.g.nx, y = (v / f.g.nx) % f.g.ny, z = v / (f.g.nx * f.g.ny);
      occ[k] = occupancy(f, x, y, z);
    }
  });
  return occ;
}

// One step of the local volume fit: each boundary voxel of object L moves its margin by the
// Gaussian-weighted mean deficit of L around it (points L should own minus points it won). A
// staircase's cut corners and filled notches cancel in that mean; a thin sheet's or rod's loss
// does not, so there the margins grow until the object keeps its volume.
void fit_step(Field& f, const std::vector<Occupancy>& occ, float gain) {
  constexpr int r = 2;
  constexpr float kSigma = 1.0f;
  const Grid& g = f.g;
  static const auto gauss = [] {  // exp(-d^2 / 2 sigma^2) over the (2r + 1)^3 box
    std::array<float, (2 * r + 1) * (2 * r + 1) * (2 * r + 1)> t{};
    for (int dz = -r; dz <= r; ++dz)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          t[size_t(((dz + r) * (2 * r + 1) + dy + r) * (2 * r + 1) + dx + r)] =
              std::exp(-0.5f * float(dx * dx + dy * dy + dz * dz) / (kSigma * kSigma));
    return t;
  }();
  std::array<ptrdiff_t, (2 * r + 1) * (2 * r + 1) * (2 * r + 1)> offsets{};  // of the box's voxels, as gauss
  for (int dz = -r, t = 0; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx, ++t) offsets[size_t(t)] = (ptrdiff_t(dz) * g.ny + dy) * g.nx + dx;
  std::vector<float> next(f.active.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, f.active.size(), 1024), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t k = range.begin(); k < range.end(); ++k) {
      const int32_t v = f.active[k];
      const int x = v % g.nx, y = (v / g.nx) % g.ny, z = v / (g.nx * g.ny);
      const uint8_t own = f.objects[size_t(v)];
      float deficit = 0, weight = 0;
      auto add = [&](size_t u, float w) {
        const int32_t s = f.slot[u];
        if (s < 0) return;
        const Occupancy& o = occ[size_t(s)];
        if (f.objects[u] == own) {
          deficit += w * float(kPoints3 - o.own);
          weight += w;
        } else {
          deficit -= w * float(o.won_by(own));
        }
      };
      if (x >= r && y >= r && z >= r && x + r < g.nx && y + r < g.ny && z + r < g.nz) {
        for (size_t t = 0; t < gauss.size(); ++t) add(size_t(ptrdiff_t(v) + offsets[t]), gauss[t]);
      } else {
        for (int dz = -r; dz <= r; ++dz)
          for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) {
              const int ux = x + dx, uy = y + dy, uz = z + dz;
              if (ux < 0 || uy < 0 || uz < 0 || ux >= g.nx || uy >= g.ny || uz >= g.nz) continue;
              add(g.at(ux, uy, uz), gauss[size_t(((dz + r) * (2 * r + 1) + dy + r) * (2 * r + 1) + dx + r)]);
            }
      }
      next[k] = std::clamp(f.bias[k] + gain * deficit / (weight * kPoints3), -1.0f, 2.0f);
    }
  });
  f.bias = std::move(next);
}

}  // namespace

BoundaryFieldResult make_boundary_field(const std::array<uint32_t, 3>& dims, std::span<const uint8_t> objects,
                                        const BoundaryFieldOptions& options) {
  const Grid g{int(dims[0]), int(dims[1]), int(dims[2])};
  BoundaryFieldResult result;
  result.volume_ratio.assign(kObjects, 0.0);
  if (g.count() == 0 || objects.size() != g.count()) return result;
  // The margins are read as stored (one byte a voxel); only the active voxels' floats are kept,
  // for the fit. At full size the float field is hundreds of megabytes.
  Field f{g, objects, std::vector<uint8_t>(g.count()), {}, {}, {}, std::vector<int32_t>(g.count(), -1)};
  {
    const std::vector<uint8_t> lo = box_extreme(g, objects, 1, false), hi = box_extreme(g, objects, 1, true);
    for (size_t i = 0; i < g.count(); ++i)
      if (lo[i] != hi[i]) f.slot[i] = int32_t(f.active.size()), f.active.push_back(int32_t(i));
  }
  f.active_margin.resize(f.active.size());
  smoothed_margins(g, objects, std::max(options.sigma, 0.05f), [&](size_t i, float m) {
    f.stored[i] = quantise(m);
    if (f.slot[i] >= 0) f.active_margin[size_t(f.slot[i])] = m;
  });
  auto step_done = [&] {
    if (options.step_done) options.step_done();
  };
  step_done();
  f.bias.assign(f.active.size(), 0.0f);
  std::vector<Occupancy> occ = all_occupancies(f);
  step_done();
  for (int it = 0; it < options.fit_iterations; ++it) {
    fit_step(f, occ, 0.5f);
    f.store_active();
    step_done();
    occ = all_occupancies(f);
    step_done();
  }
  std::vector<double> won(kObjects, 0), voxels(kObjects, 0);
  for (size_t i = 0; i < g.count(); ++i) {
    voxels[objects[i]] += 1;
    if (f.slot[i] < 0) {
      won[objects[i]] += 1;
      continue;
    }
    const Occupancy& o = occ[size_t(f.slot[i])];
    won[objects[i]] += double(o.own) / kPoints3;
    for (int k = 0; k < o.foreign_count; ++k) won[o.foreign[k]] += double(o.won[k]) / kPoints3;
  }
  for (int o = 0; o < kObjects; ++o)
    if (voxels[size_t(o)] > 0) result.volume_ratio[size_t(o)] = won[size_t(o)] / voxels[size_t(o)];
  result.active_voxels = f.active.size();
  // The per-voxel index let go before the texels are allocated: at full size it is hundreds of
  // megabytes. The stored margins hold the fitted bias already.
  std::vector<int32_t>().swap(f.slot);
  std::vector<int32_t>().swap(f.active);
  std::vector<float>().swap(f.bias);
  std::vector<float>().swap(f.active_margin);

  result.texels.resize(g.count());
  std::vector<uint64_t> mixed_count(size_t(g.nz), 0);
  tbb::parallel_for(0, g.nz, [&](int z) {
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t i = g.at(x, y, z);
        const uint8_t o = objects[i];
        bool mixed = false;
        for (int c = 1; c < 8 && !mixed; ++c)
          mixed = objects[g.clamped(x + (c & 1), y + ((c >> 1) & 1), z + (c >> 2))] != o;
        result.texels[i] = {o, uint8_t((mixed ? pack::kBoundaryMixed : 0) | f.stored[i])};
        if (mixed) ++mixed_count[size_t(z)];
      }
  });
  for (uint64_t c : mixed_count) result.mixed_cells += c;
  step_done();
  return result;
}

}  // namespace limner
