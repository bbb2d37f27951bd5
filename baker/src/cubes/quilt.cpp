// Building blocks of the Wang cube synthesis (paper 4.1, 4.2): sample blocks, the corner, edge
// and face rewrites through bounded graph cuts, and the per-cube quilting plan. Continuity needs
// only thin forced regions; see docs/cubes.md for the geometry.
#include <algorithm>
#include <cmath>
#include <string>

#include "cubes_internal.h"

namespace limner::cubes_detail {

Status check_sample(const Volume& s, int C, int colours) {
  if (s.channels != 1 && s.channels != 3)
    return make_error(Errc::invalid_argument, "sample must have 1 or 3 channels, has " + std::to_string(s.channels));
  if (C < 4) return make_error(Errc::invalid_argument, "cube size must be at least 4, got " + std::to_string(C));
  if (colours < 2 || colours > 4)
    return make_error(Errc::invalid_argument, "colours per axis must be 2, 3 or 4, got " + std::to_string(colours));
  for (int a = 0; a < 3; ++a)
    if (s.grid.dims[size_t(a)] < 2 * int64_t(C))
      return make_error(Errc::invalid_argument,
                        std::string("sample is ") + std::to_string(s.grid.dims[0]) + "x" +
                            std::to_string(s.grid.dims[1]) + "x" + std::to_string(s.grid.dims[2]) +
                            ": it must be at least two cubes (" + std::to_string(2 * C) + " voxels) on every axis");
  if (s.data.size() != size_t(s.grid.voxel_count()) * size_t(s.channels))
    return make_error(Errc::invalid_argument, "sample data size does not match its dims and channels");
  return {};
}

Block extract(const Volume& s, const Origin& o, int C) {
  const int ch = s.channels;
  Block b(size_t(C) * C * C * ch);
  const int64_t X = s.grid.dims[0], Y = s.grid.dims[1];
  for (int z = 0; z < C; ++z)
    for (int y = 0; y < C; ++y) {
      const float* src = s.data.data() + size_t(((o[2] + z) * Y + (o[1] + y)) * X + o[0]) * ch;
      std::copy(src, src + size_t(C) * ch, b.data() + size_t((z * C + y) * C) * ch);
    }
  return b;
}

Origin random_origin(SplitMix64& rng, const Volume& s, int C) {
  Origin o{};
  for (int a = 0; a < 3; ++a) o[size_t(a)] = int64_t(rng.below(uint64_t(s.grid.dims[size_t(a)] - C + 1)));
  return o;
}

double neighbour_mean(const Volume& s) {
  const int ch = s.channels;
  const int64_t X = s.grid.dims[0], Y = s.grid.dims[1], Z = s.grid.dims[2];
  double sum = 0;
  int64_t count = 0;
  const int64_t zstep = std::max<int64_t>(1, Z / 32);  // a few dozen slices are plenty for a mean
  for (int64_t z = 0; z + 1 < Z; z += zstep)
    for (int64_t y = 0; y + 1 < Y; ++y)
      for (int64_t x = 0; x + 1 < X; ++x) {
        const float* p = s.data.data() + size_t((z * Y + y) * X + x) * ch;
        const size_t st[3] = {size_t(ch), size_t(X * ch), size_t(X * Y * ch)};
        for (int a = 0; a < 3; ++a) {
          float d = 0;
          for (int k = 0; k < ch; ++k) d += std::fabs(p[st[a] + size_t(k)] - p[k]);
          sum += d;
          ++count;
        }
      }
  const double m = count ? sum / double(count) : 0.0;
  return m > 1e-12 ? m : 1.0;
}

Geometry make_geometry(const CubeSynthesisOptions& o, double nat) {
  Geometry g;
  g.C = o.cube_size;
  g.h = g.C / 2;
  const float half = float(std::min(g.h, g.C - g.h));
  g.band = std::clamp(o.band_depth, 0.5f, half - 1.0f);
  g.free_half = 1.5f;
  g.ap = 1.5f * float(g.C);  // flat over the face: the reach at the face's corners stays 0.88 of the centre's
  // The edge core must cover the voxels next to an edge where two face layers' voxels touch
  // diagonally (radius ~1.6 at C = 16): a narrower core left a seam along every edge that no cut
  // or fusion could remove (worst edge ratio 1.3 against 1.1 on the MRI). Small cubes scale it.
  g.edge_core = std::max(1.0f, std::min(2.2f, 0.55f * half));
  g.edge_core_min = std::max(1.0f, std::min(1.6f, 0.75f * g.edge_core));
  g.edge_r = std::min(2.5f, half - g.edge_core);
  g.corner_r = std::min(3.0f, half);
  g.fuse_iterations = o.fuse_seams ? 200 : 0;
  g.fuse_reach = 1;
  g.reach_cost = float(std::max(0.0, double(o.reach_penalty)) * nat);
  return g;
}

namespace {

inline size_t vidx(int C, int x, int y, int z) { return size_t((z * C + y) * C + x); }

// Maps a coordinate of a block that straddles a plane at 0 / C into the block that is centred
// on that plane (the plane between its layers h-1 and h).
inline int straddle(const Geometry& g, int x) { return x >= g.C - g.h ? x - (g.C - g.h) : x + g.h; }

// A smooth random function along a line of C voxels, in [0, 1] (linear between 4 random knots).
std::vector<float> smooth_line(int C, SplitMix64& rng) {
  float knot[4];
  for (float& k : knot) k = float(rng.below(1u << 20)) / float(1u << 20);
  std::vector<float> f(static_cast<size_t>(C));
  for (int w = 0; w < C; ++w) {
    const float t = (float(w) + 0.5f) / float(C) * 3.0f;
    const int i = std::min(2, int(t));
    f[size_t(w)] = knot[i] + (knot[i + 1] - knot[i]) * (t - float(i));
  }
  return f;
}

// Cuts `patch` into `dst`; voxels taken from the patch get `id` in `source`.
CutStats paste(Block& dst, const Block& patch, const std::vector<uint8_t>& constraint, float cost, int ch, int C,
               bool gradient_normalised, std::vector<uint8_t>& source, uint8_t id) {
  const CutResult cut = graph_cut(dst, patch, {C, C, C}, ch, constraint, gradient_normalised, cost);
  const size_t n = size_t(C) * C * C;
  for (size_t v = 0; v < n; ++v)
    if (cut.take_b[v]) {
      std::copy(patch.data() + v * ch, patch.data() + (v + 1) * ch, dst.data() + v * ch);
      source[v] = id;
    }
  return CutStats{cut.cost, cut.seam_pairs, 1};
}

}  // namespace

// Rewrites both ends of edge volume `e` (line direction d) from the corner volume: the 2x2x2
// voxels at each corner are forced, a cut inside a ball around the corner joins them.
CutStats apply_corner_volume(Block& e, int d, const Block& corner, int ch, const Geometry& g,
                             bool gradient_normalised) {
  const int C = g.C;
  const size_t n = size_t(C) * C * C;
  std::vector<uint8_t> constraint(n);
  Block patch(n * ch);
  for (int z = 0; z < C; ++z)
    for (int y = 0; y < C; ++y)
      for (int x = 0; x < C; ++x) {
        const int p[3] = {x, y, z};
        const size_t v = vidx(C, x, y, z);
        const bool high = p[d] >= C - g.h;
        int k[3] = {x, y, z};
        k[d] = straddle(g, p[d]);
        const float* src = corner.data() + vidx(C, k[0], k[1], k[2]) * ch;
        std::copy(src, src + ch, patch.data() + v * ch);
        float r2 = 0;
        for (int a = 0; a < 3; ++a) {
          const float c = a == d ? (high ? float(C) : 0.0f) : float(g.h);
          r2 += (float(p[a]) + 0.5f - c) * (float(p[a]) + 0.5f - c);
        }
        const float r = std::sqrt(r2);
        constraint[v] = r < 1.0f ? kCutTakeB : r < g.corner_r ? kCutFree : kCutKeepA;
      }
  const Block original = e;
  std::vector<uint8_t> source(n, 0);
  const CutStats stats = paste(e, patch, constraint, g.reach_cost, ch, C, gradient_normalised, source, 1);
  if (g.fuse_iterations > 0) {
    std::vector<uint8_t> fixed(n);
    for (size_t v = 0; v < n; ++v) fixed[v] = constraint[v] == kCutTakeB;
    fuse_seams(e, C, ch, {&original, &patch}, source, fixed, g.fuse_iterations, g.fuse_reach);
  }
  return stats;
}

// Rewrites the four edge regions of face volume `f` (normal `axis`) from the edge volumes: the
// two voxels of each cross-section next to the line are forced (the ones a cube's edge shows),
// a cut inside a half cylinder around the line joins them to the face volume.
CutStats apply_edge_volumes(Block& f, int axis, const std::array<Block, 3>& edges, int ch, const Geometry& g,
                            bool gradient_normalised, uint64_t seed) {
  const int C = g.C;
  CutStats stats;
  const size_t n = size_t(C) * C * C;
  std::vector<uint8_t> constraint(n), source(n, 0), fixed(n, 0);
  const Block original = f;
  std::array<Block, 2> patches;  // one per line direction, in the order applied
  SplitMix64 rng(seed);
  auto line_distance = [&](const int p[3], int across) {
    const bool hi = p[across] >= C - g.h;
    const float da = float(p[axis]) + 0.5f - float(g.h);
    const float db = float(p[across]) + 0.5f - (hi ? float(C) : 0.0f);
    return std::sqrt(da * da + db * db);
  };
  int done = -1;  // line direction already applied
  for (int d = 0; d < 3; ++d) {
    if (d == axis) continue;
    const int b = 3 - axis - d;  // the in-plane axis across which the lines lie
    // The forced core varies in radius along the line (from the voxels a cube edge shows to
    // edge_r), so the cut around it does not sit at one distance from every edge.
    const std::vector<float> field[2] = {smooth_line(C, rng), smooth_line(C, rng)};  // lines at b = 0, C
    Block& patch = patches[done < 0 ? 0 : 1];
    patch.resize(n * ch);
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x) {
          const int p[3] = {x, y, z};
          const size_t v = vidx(C, x, y, z);
          int e[3] = {x, y, z};
          e[b] = straddle(g, p[b]);
          const float* src = edges[size_t(d)].data() + vidx(C, e[0], e[1], e[2]) * ch;
          std::copy(src, src + ch, patch.data() + v * ch);
          const float r = line_distance(p, b);
          const float core =
              g.edge_core_min + (g.edge_core - g.edge_core_min) * field[p[b] >= C - g.h ? 1 : 0][size_t(p[d])];
          uint8_t k;
          if (r < 1.0f)
            k = kCutTakeB, fixed[v] = 1;
          else if (done >= 0 && line_distance(p, 3 - axis - done) < 1.0f)
            k = kCutKeepA;
          else
            k = r < core ? kCutTakeB : r < core + g.edge_r ? kCutFree : kCutKeepA;
          constraint[v] = k;
        }
    const CutStats s =
        paste(f, patch, constraint, g.reach_cost, ch, C, gradient_normalised, source, uint8_t(done < 0 ? 1 : 2));
    stats.cost += s.cost;
    stats.pairs += s.pairs;
    ++stats.cuts;
    done = d;
  }
  if (g.fuse_iterations > 0)
    fuse_seams(f, C, ch, {&original, &patches[0], &patches[1]}, source, fixed, g.fuse_iterations, g.fuse_reach);
  return stats;
}

namespace {

// A smooth random field over a face, in [0, 1]: bilinear over a 4x4 grid of random values, so
// the cut between a face volume and the cube body lies at a different depth everywhere.
std::vector<float> depth_field(int C, SplitMix64& rng) {
  float grid[4][4];
  for (auto& row : grid)
    for (float& v : row) v = float(rng.below(1u << 20)) / float(1u << 20);
  std::vector<float> f(size_t(C) * C);
  for (int v = 0; v < C; ++v)
    for (int u = 0; u < C; ++u) {
      const float gu = (float(u) + 0.5f) / float(C) * 3.0f, gv = (float(v) + 0.5f) / float(C) * 3.0f;
      const int iu = std::min(2, int(gu)), iv = std::min(2, int(gv));
      const float fu = gu - float(iu), fv = gv - float(iv);
      const float a = grid[iv][iu] + (grid[iv][iu + 1] - grid[iv][iu]) * fu;
      const float b = grid[iv + 1][iu] + (grid[iv + 1][iu + 1] - grid[iv + 1][iu]) * fu;
      f[size_t(v) * C + u] = a + (b - a) * fv;
    }
  return f;
}

}  // namespace

CubePlan plan_cube(const pack::CubeFaces& faces, const FaceVolumes& fv, int ch, const Geometry& g, uint64_t seed) {
  const int C = g.C;
  const size_t n = size_t(C) * C * C;
  CubePlan plan;
  const int neg[3] = {faces.neg_x, faces.neg_y, faces.neg_z};
  const int pos[3] = {faces.pos_x, faces.pos_y, faces.pos_z};
  const float c2 = float(C) / 2.0f;
  SplitMix64 rng(seed);
  auto face_layer = [&](const int p[3], int axis) { return p[axis] == 0 || p[axis] == C - 1; };
  for (int a = 0; a < 3; ++a) {
    const Block& fneg = fv[size_t(a)][size_t(neg[a])];
    const Block& fpos = fv[size_t(a)][size_t(pos[a])];
    const std::vector<float> field[2] = {depth_field(C, rng), depth_field(C, rng)};  // - and + face
    Block& patch = plan.patch[size_t(a)];
    std::vector<uint8_t>& constraint = plan.constraint[size_t(a)];
    patch.resize(n * ch);
    constraint.resize(n);
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x) {
          const int p[3] = {x, y, z};
          const size_t v = vidx(C, x, y, z);
          const bool hi = p[a] >= C - g.h;  // + face half
          int u[3] = {x, y, z};
          u[a] = straddle(g, p[a]);
          const float* src = (hi ? fpos : fneg).data() + vidx(C, u[0], u[1], u[2]) * ch;
          std::copy(src, src + ch, patch.data() + v * ch);
          const int depth = hi ? C - 1 - p[a] : p[a];  // 0 = the face layer
          uint8_t k;
          if (depth == 0)
            k = kCutTakeB;
          else if ((a > 0 && face_layer(p, 0)) || (a > 1 && face_layer(p, 1)))
            k = kCutKeepA;  // done: keep
          else if ((a < 1 && face_layer(p, 1)) || (a < 2 && face_layer(p, 2)))
            k = kCutIgnore;  // rewritten later
          else {
            // Half-ellipsoid around the face centre, its depth modulated by the random field:
            // inside its core the face volume is kept, around the core the cut is free.
            const int b0 = a == 0 ? 1 : 0, b1 = a == 2 ? 1 : 2;
            float q2 = 0;
            for (int o = 0; o < 3; ++o)
              if (o != a) q2 += (float(p[o]) + 0.5f - c2) * (float(p[o]) + 0.5f - c2);
            const float taper = std::sqrt(std::max(0.0f, 1.0f - q2 / (g.ap * g.ap)));
            const float lo = std::min(g.band, 1.5f + g.free_half);  // the cut hugs the face layer only for thin bands
            const float reach = lo + (g.band * taper - lo) * field[hi ? 1 : 0][size_t(p[b1]) * C + size_t(p[b0])];
            const float d = float(depth);
            k = d + g.free_half <= reach ? kCutTakeB : d <= reach + g.free_half ? kCutFree : kCutKeepA;
            // Forced only where this face is the nearest one (the cube's pyramid of this face):
            // forcing it next to another face's layer would put a hard seam one voxel inside
            // that face. Between the pyramids the cut is free.
            if (k == kCutTakeB)
              for (int b = 0; b < 3; ++b)
                if (b != a && std::min(p[b], C - 1 - p[b]) < depth + 2) k = kCutFree;
          }
          constraint[v] = k;
          if (k == kCutFree) plan.scored.push_back(uint32_t(v) * 3 + uint32_t(a));
        }
  }
  return plan;
}

double block_mismatch(const Block& cube, const CubePlan& plan, int ch) {
  double m = 0;
  for (uint32_t code : plan.scored) {
    const size_t v = code / 3;
    const float* a = cube.data() + v * ch;
    const float* b = plan.patch[code % 3].data() + v * ch;
    for (int k = 0; k < ch; ++k) m += std::fabs(a[k] - b[k]);
  }
  return m;
}

// One synthesis attempt of a cube: base block quilted with its face volumes, axis by axis.
CutStats quilt_cube(Block& cube, const CubePlan& plan, int ch, const Geometry& g, bool gradient_normalised) {
  const int C = g.C;
  const size_t n = size_t(C) * C * C;
  CutStats stats;
  const Block base = cube;
  std::vector<uint8_t> source(n, 0);
  for (int a = 0; a < 3; ++a) {
    const CutStats s = paste(cube, plan.patch[size_t(a)], plan.constraint[size_t(a)], g.reach_cost, ch, C,
                             gradient_normalised, source, uint8_t(1 + a));
    stats.cost += s.cost;
    stats.pairs += s.pairs;
    ++stats.cuts;
  }
  if (g.fuse_iterations > 0) {
    std::vector<uint8_t> fixed(n);  // the face layers: shared with the neighbours in every tiling
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x)
          fixed[vidx(C, x, y, z)] = x == 0 || y == 0 || z == 0 || x == C - 1 || y == C - 1 || z == C - 1;
    fuse_seams(cube, C, ch, {&base, &plan.patch[0], &plan.patch[1], &plan.patch[2]}, source, fixed, g.fuse_iterations,
               g.fuse_reach);
  }
  return stats;
}

// Mean |difference| of neighbouring voxels inside a block (summed over channels).
double block_activity(const Block& b, int C, int ch) {
  double sum = 0;
  int64_t n = 0;
  const size_t st[3] = {size_t(ch), size_t(C) * ch, size_t(C) * C * ch};
  for (int z = 0; z < C; ++z)
    for (int y = 0; y < C; ++y)
      for (int x = 0; x < C; ++x) {
        const int p[3] = {x, y, z};
        const float* v = b.data() + vidx(C, x, y, z) * ch;
        for (int a = 0; a < 3; ++a) {
          if (p[a] + 1 >= C) continue;
          for (int k = 0; k < ch; ++k) sum += std::fabs(v[st[a] + size_t(k)] - v[k]);
          ++n;
        }
      }
  return n ? sum / double(n) : 0.0;
}

// Mean |F_a1 - F_a2| (summed over channels) of face volumes of two axes on the voxels next to
// their shared edge lines (the ones a cube edge shows), over all colour pairs and the four
// quadrants around a line.
double edge_mismatch(const FaceVolumes& fv, int colours, int ch, const Geometry& g) {
  const int C = g.C, h = g.h;
  double sum = 0;
  int64_t count = 0;
  for (int a1 = 0; a1 < 3; ++a1)
    for (int a2 = a1 + 1; a2 < 3; ++a2) {
      const int d = 3 - a1 - a2;
      for (int c1 = 0; c1 < colours; ++c1)
        for (int c2 = 0; c2 < colours; ++c2) {
          const Block& f1 = fv[size_t(a1)][size_t(c1)];
          const Block& f2 = fv[size_t(a2)][size_t(c2)];
          for (int o1 = -1; o1 < 1; ++o1)
            for (int o2 = -1; o2 < 1; ++o2)
              for (int w = 0; w < C; ++w) {
                int p1[3], p2[3];
                p1[a1] = o1 + h;                // f1: plane normal a1, centred on its plane
                p1[a2] = o2 < 0 ? o2 + C : o2;  // aligned with the cube holding the voxel
                p1[d] = w;
                p2[a2] = o2 + h;
                p2[a1] = o1 < 0 ? o1 + C : o1;
                p2[d] = w;
                const float* x1 = f1.data() + vidx(C, p1[0], p1[1], p1[2]) * ch;
                const float* x2 = f2.data() + vidx(C, p2[0], p2[1], p2[2]) * ch;
                float m = 0;
                for (int k = 0; k < ch; ++k) m += std::fabs(x1[k] - x2[k]);
                sum += m;
                ++count;
              }
        }
    }
  return count ? sum / double(count) : 0.0;
}

double block_overlap(const Origin& a, const Origin& b, int C) {
  double common = 1;
  for (size_t k = 0; k < 3; ++k) common *= double(std::max<int64_t>(0, C - std::abs(a[k] - b[k])));
  return common / (double(C) * C * C);
}

double BlockPicker::overlap(const Origin& o) const {
  double worst = 0;
  for (const Origin& t : taken_) worst = std::max(worst, block_overlap(o, t, C_));
  return worst;
}

std::vector<Origin> BlockPicker::draw(SplitMix64& rng, int count) const {
  std::vector<Origin> out;
  for (double bound : {0.0, 0.125, 0.25, 0.5, 1.0}) {
    for (int tries = 0; tries < 64 * count && int(out.size()) < count; ++tries) {
      const Origin o = random_origin(rng, *sample_, C_);
      if (overlap(o) <= bound && std::find(out.begin(), out.end(), o) == out.end()) out.push_back(o);
    }
    if (int(out.size()) >= count) break;
  }
  return out;
}

}  // namespace limner::cubes_detail
