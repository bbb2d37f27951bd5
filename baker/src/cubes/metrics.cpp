// Texture metrics that look where a cube texture's defects could hide: seams at every offset from
// the cube grid, periodicity at lags C and 2C, near-copies among cubes, roughness. They follow the
// definitions of ../shared/tools/texture_probe so the bench, the report and the probe agree.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "limner/cubes.h"

namespace limner {
namespace {

// Channel mean of every voxel.
std::vector<double> grey(const Volume& v) {
  const size_t n = size_t(v.grid.voxel_count());
  std::vector<double> g(n);
  const int ch = v.channels;
  for (size_t i = 0; i < n; ++i) {
    double s = 0;
    for (int k = 0; k < ch; ++k) s += v.data[i * ch + size_t(k)];
    g[i] = s / ch;
  }
  return g;
}

double pearson_sums(double n, double sa, double sb, double saa, double sbb, double sab) {
  const double cov = sab / n - (sa / n) * (sb / n);
  const double va = saa / n - (sa / n) * (sa / n), vb = sbb / n - (sb / n) * (sb / n);
  return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
}

// Largest Pearson autocorrelation over the axes at `lag` of a grey volume of dims d.
double autocorrelation_of(const std::vector<double>& g, const int64_t d[3], int lag) {
  const int64_t stride[3] = {1, d[0], d[0] * d[1]};
  double best = 0;
  bool any = false;
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= lag + 4) continue;
    double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (int64_t z = 0; z < d[2] - (a == 2 ? lag : 0); ++z)
      for (int64_t y = 0; y < d[1] - (a == 1 ? lag : 0); ++y)
        for (int64_t x = 0; x < d[0] - (a == 0 ? lag : 0); ++x) {
          const size_t s = size_t(x + y * stride[1] + z * stride[2]);
          const double p = g[s], q = g[s + size_t(stride[a] * lag)];
          n += 1, sa += p, sb += q, saa += p * p, sbb += q * q, sab += p * q;
        }
    const double c = pearson_sums(n, sa, sb, saa, sbb, sab);
    best = any ? std::max(best, c) : c;
    any = true;
  }
  return best;
}

}  // namespace

TextureProbe probe_texture(const Volume& v, int C) {
  TextureProbe r;
  const int64_t d[3] = {v.grid.dims[0], v.grid.dims[1], v.grid.dims[2]};
  const int ch = v.channels;
  if (C <= 0 || d[0] < 2 || d[1] < 2 || d[2] < 2 || v.data.size() < size_t(v.grid.voxel_count()) * size_t(ch)) return r;
  r.face.assign(size_t(C), 0.0);
  r.edge.assign(size_t(C), 0.0);
  const int64_t stride[3] = {1, d[0], d[0] * d[1]};
  // Offset of every coordinate from the cube grid, per axis (the inner loop then only compares).
  std::array<std::vector<int>, 3> phase;
  for (int a = 0; a < 3; ++a)
    for (int64_t i = 0; i < d[a]; ++i) phase[size_t(a)].push_back(int(i % C));
  tbb::parallel_for(0, C, [&](int off) {
    double sum[3] = {0, 0, 0};  // face, edge, rest
    int64_t count[3] = {0, 0, 0};
    const int before = (off + C - 1) % C;  // pair (i, i+1) crosses the plane at `off` when i has this phase
    for (int a = 0; a < 3; ++a) {
      const int o1 = a == 0 ? 1 : 0, o2 = a == 2 ? 1 : 2;
      for (int64_t z = 0; z < d[2] - (a == 2); ++z)
        for (int64_t y = 0; y < d[1] - (a == 1); ++y) {
          const int64_t p[3] = {0, y, z};
          for (int64_t x = 0; x < d[0] - (a == 0); ++x) {
            const int64_t q[3] = {x, p[1], p[2]};
            const int f1 = phase[size_t(o1)][size_t(q[o1])], f2 = phase[size_t(o2)][size_t(q[o2])];
            const bool near = f1 == off || f1 == before || f2 == off || f2 == before;
            const bool on = phase[size_t(a)][size_t(q[a])] == before;
            if (near && !on) continue;
            const size_t s = size_t(x + y * stride[1] + z * stride[2]), t = s + size_t(stride[a]);
            double diff = 0;
            for (int k = 0; k < ch; ++k)
              diff += std::fabs(double(v.data[t * ch + size_t(k)]) - v.data[s * ch + size_t(k)]);
            const int cat = near ? 1 : on ? 0 : 2;
            sum[cat] += diff;
            ++count[cat];
          }
        }
    }
    const double rest = count[2] ? sum[2] / double(count[2]) : 0.0;
    if (rest > 0) {
      r.face[size_t(off)] = count[0] ? sum[0] / double(count[0]) / rest : 0.0;
      r.edge[size_t(off)] = count[1] ? sum[1] / double(count[1]) / rest : 0.0;
    }
  });
  r.worst_face = *std::max_element(r.face.begin(), r.face.end());
  r.worst_edge = *std::max_element(r.edge.begin(), r.edge.end());
  const std::vector<double> g = grey(v);
  r.autocorrelation_c = autocorrelation_of(g, d, C);
  r.autocorrelation_2c = autocorrelation_of(g, d, 2 * C);
  return r;
}

double autocorrelation(const Volume& v, int lag) {
  if (lag <= 0 || v.data.size() < size_t(v.grid.voxel_count()) * size_t(v.channels)) return 0.0;
  const int64_t d[3] = {v.grid.dims[0], v.grid.dims[1], v.grid.dims[2]};
  return autocorrelation_of(grey(v), d, lag);
}

double interior_correlation(const CubeSet& set) {
  const int C = set.cube_size, ch = set.channels, count = set.cube_count();
  if (C < 3 || count < 2 || set.texels.size() < set.cube_voxels() * size_t(ch) * size_t(count)) return 0.0;
  std::vector<std::vector<double>> inner(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const float* cube = set.cube(i);
    for (int z = 1; z < C - 1; ++z)
      for (int y = 1; y < C - 1; ++y)
        for (int x = 1; x < C - 1; ++x) {
          double s = 0;
          for (int k = 0; k < ch; ++k) s += cube[size_t((z * C + y) * C + x) * ch + size_t(k)];
          inner[size_t(i)].push_back(s / ch);
        }
  }
  double total = 0;
  int pairs = 0;
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < i; ++j) {
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      const auto& a = inner[size_t(i)];
      const auto& b = inner[size_t(j)];
      for (size_t v = 0; v < a.size(); ++v)
        sa += a[v], sb += b[v], saa += a[v] * a[v], sbb += b[v] * b[v], sab += a[v] * b[v];
      total += pearson_sums(double(a.size()), sa, sb, saa, sbb, sab);
      ++pairs;
    }
  return total / pairs;
}

double mean_neighbour_difference(const Volume& v) {
  const int64_t d[3] = {v.grid.dims[0], v.grid.dims[1], v.grid.dims[2]};
  const int ch = v.channels;
  if (v.data.size() < size_t(v.grid.voxel_count()) * size_t(ch)) return 0.0;
  const int64_t stride[3] = {1, d[0], d[0] * d[1]};
  double sum = 0;
  int64_t n = 0;
  for (int a = 0; a < 3; ++a)
    for (int64_t z = 0; z < d[2] - (a == 2); ++z)
      for (int64_t y = 0; y < d[1] - (a == 1); ++y)
        for (int64_t x = 0; x < d[0] - (a == 0); ++x) {
          const size_t s = size_t(x + y * stride[1] + z * stride[2]), t = s + size_t(stride[a]);
          for (int k = 0; k < ch; ++k)
            sum += std::fabs(double(v.data[t * ch + size_t(k)]) - v.data[s * ch + size_t(k)]);
          ++n;
        }
  return n ? sum / double(n) : 0.0;
}

}  // namespace limner
