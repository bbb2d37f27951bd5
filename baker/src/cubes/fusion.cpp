// Gradient-domain fusion of a quilted block (Perez et al. 2003, "Poisson image editing"; Agarwala
// et al. 2004 pair it with graph cuts in "Interactive digital photomontage"). A cut between two
// unrelated blocks leaves a jump wherever their values differ; here every neighbour pair keeps
// its own source's difference, a pair across a seam gets the mean of both sources' differences,
// and the block is solved for those differences in the least-squares sense with the forced
// voxels held fixed. The jump spreads into a smooth correction: the texture keeps its fine
// detail (nothing is blurred) and the seam stops showing.
#include <cmath>
#include <vector>

#include "cubes_internal.h"

namespace limner::cubes_detail {

void fuse_seams(Block& out, int C, int ch, const std::vector<const Block*>& sources, const std::vector<uint8_t>& source,
                const std::vector<uint8_t>& forced, int iterations, int reach) {
  const size_t n = size_t(C) * C * C;
  const size_t stride[3] = {1, size_t(C), size_t(C) * C};
  // Only voxels within `reach` of a seam move: the correction stays local, so blocks that share
  // a seam-free neighbourhood (and the periodicity that would come with a global shift) do not.
  std::vector<uint8_t> fixed(n, 1);
  bool any_seam = false;
  for (int z = 0; z < C; ++z)
    for (int y = 0; y < C; ++y)
      for (int x = 0; x < C; ++x) {
        const size_t v = size_t((z * C + y) * C + x);
        const int p[3] = {x, y, z};
        bool seam = false;
        for (int a = 0; a < 3; ++a) seam = seam || (p[a] + 1 < C && source[v] != source[v + stride[a]]);
        if (!seam) continue;
        any_seam = true;
        for (int dz = -reach; dz <= reach + 1; ++dz)
          for (int dy = -reach; dy <= reach + 1; ++dy)
            for (int dx = -reach; dx <= reach + 1; ++dx) {
              const int q[3] = {x + dx, y + dy, z + dz};
              if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= C || q[1] >= C || q[2] >= C) continue;
              fixed[size_t((q[2] * C + q[1]) * C + q[0])] = 0;
            }
      }
  if (!any_seam) return;
  for (size_t v = 0; v < n; ++v) fixed[v] = fixed[v] || forced[v];
  // Neighbours of voxel v inside the block: up to 6, as (index, axis sign) pairs.
  auto for_neighbours = [&](size_t v, auto&& fn) {
    const int p[3] = {int(v % size_t(C)), int((v / size_t(C)) % size_t(C)), int(v / (size_t(C) * C))};
    for (int a = 0; a < 3; ++a) {
      if (p[a] > 0) fn(v - stride[a]);
      if (p[a] + 1 < C) fn(v + stride[a]);
    }
  };
  std::vector<double> x(n), b(n), r(n), p(n), ap(n);
  for (int k = 0; k < ch; ++k) {
    auto value = [&](uint8_t src, size_t v) { return double((*sources[src])[v * size_t(ch) + size_t(k)]); };
    for (size_t v = 0; v < n; ++v) x[v] = out[v * size_t(ch) + size_t(k)];
    // b_v = sum over neighbours w of the target difference x_v - x_w.
    for (size_t v = 0; v < n; ++v) {
      b[v] = 0;
      if (fixed[v]) continue;
      for_neighbours(v, [&](size_t w) {
        const uint8_t sv = source[v], sw = source[w];
        b[v] += sv == sw ? value(sv, v) - value(sv, w)
                         : 0.5 * ((value(sv, v) - value(sv, w)) + (value(sw, v) - value(sw, w)));
      });
    }
    auto apply = [&](const std::vector<double>& in, std::vector<double>& res, bool with_fixed) {
      for (size_t v = 0; v < n; ++v) {
        if (fixed[v]) {
          res[v] = 0;
          continue;
        }
        double s = 0;
        for_neighbours(v, [&](size_t w) { s += in[v] - ((fixed[w] && !with_fixed) ? 0.0 : in[w]); });
        res[v] = s;
      }
    };
    apply(x, ap, true);
    double rr = 0;
    for (size_t v = 0; v < n; ++v) {
      r[v] = fixed[v] ? 0.0 : b[v] - ap[v];
      p[v] = r[v];
      rr += r[v] * r[v];
    }
    for (int it = 0; it < iterations && rr > 1e-12 * double(n); ++it) {
      apply(p, ap, false);
      double pap = 0;
      for (size_t v = 0; v < n; ++v) pap += p[v] * ap[v];
      if (pap <= 0) break;
      const double alpha = rr / pap;
      double next = 0;
      for (size_t v = 0; v < n; ++v) {
        x[v] += alpha * p[v];
        r[v] -= alpha * ap[v];
        next += r[v] * r[v];
      }
      const double beta = next / rr;
      rr = next;
      for (size_t v = 0; v < n; ++v) p[v] = r[v] + beta * p[v];
    }
    for (size_t v = 0; v < n; ++v)
      if (!fixed[v])
        out[v * size_t(ch) + size_t(k)] = ch == 3 ? float(std::fmin(1.0, std::fmax(0.0, x[v]))) : float(x[v]);
  }
}

}  // namespace limner::cubes_detail
