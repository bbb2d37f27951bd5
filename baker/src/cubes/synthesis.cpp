// Wang cube synthesis (paper 4.1, 4.2): face volumes, optional edge volumes quilted into their
// edge regions through half-cylinder cuts, then every cube quilted from a random base block and
// its six face volumes through cuts restricted to half-ellipsoids. See docs/cubes.md.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "cubes_internal.h"
#include "limner/cubes.h"

namespace limner {

const char* edge_mode_name(EdgeMode mode) {
  switch (mode) {
    case EdgeMode::volumes: return "volumes";
    case EdgeMode::factor: return "factor";
    case EdgeMode::none: return "none";
  }
  return "?";
}

Result<EdgeMode> parse_edge_mode(std::string_view name) {
  if (name == "volumes") return EdgeMode::volumes;
  if (name == "factor") return EdgeMode::factor;
  if (name == "none") return EdgeMode::none;
  return make_error(Errc::invalid_argument,
                    "--edges must be volumes, factor or none, got '" + std::string(name) + "'");
}

namespace cubes_detail {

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

Geometry make_geometry(int C) {
  Geometry g;
  g.C = C;
  g.h = C / 2;
  const float half = float(std::min(g.h, C - g.h));
  g.r0 = std::max(1.5f, float(C) / 8.0f);
  g.r1 = std::min(std::max(g.r0 + 1.5f, float(C) / 3.0f), half - 0.5f);
  if (g.r1 < g.r0) g.r1 = g.r0;
  g.rc0 = std::min(1.8f * g.r0, half - 0.5f);  // covers where two edge cores of a face volume overlap
  g.rc1 = std::min(g.rc0 + 2.0f, half - 0.5f);
  g.an_pos = float(g.h) - 1.0f;
  g.an_neg = float(C - g.h) - 1.0f;
  g.ap = 0.81f * float(C);  // covers the face square's corners near the face (0.707 C) with margin
  return g;
}

// Maps a cube coordinate along a face axis into the face volume used by that side.
static inline int face_u(const Geometry& g, int x, bool pos) { return pos ? x - (g.C - g.h) : x + g.h; }

static inline size_t vidx(int C, int x, int y, int z) { return size_t((z * C + y) * C + x); }

// Rewrites both ends of edge volume `e` (line direction d) from the corner volume, through a cut
// in a ball shell around each corner, so that all edge volumes agree where their lines meet.
CutStats apply_corner_volume(Block& e, int d, const Block& corner, int ch, const Geometry& g, bool gradient_normalised) {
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
        k[d] = high ? p[d] - (C - g.h) : p[d] + g.h;
        const float* src = corner.data() + vidx(C, k[0], k[1], k[2]) * ch;
        std::copy(src, src + ch, patch.data() + v * ch);
        float r2 = 0;
        for (int a = 0; a < 3; ++a) {
          const float c = a == d ? (high ? float(C) : 0.0f) : float(g.h);
          r2 += (float(p[a]) + 0.5f - c) * (float(p[a]) + 0.5f - c);
        }
        const float r = std::sqrt(r2);
        constraint[v] = r < g.rc0 ? kCutTakeB : r < g.rc1 ? kCutFree : kCutKeepA;
      }
  const CutResult cut = graph_cut(e, patch, {C, C, C}, ch, constraint, gradient_normalised);
  for (size_t v = 0; v < n; ++v)
    if (cut.take_b[v]) std::copy(patch.data() + v * ch, patch.data() + (v + 1) * ch, e.data() + v * ch);
  return CutStats{cut.cost, cut.seam_pairs, 1};
}

// Rewrites the four edge regions of face volume `f` (normal `axis`) from the edge volumes.
CutStats apply_edge_volumes(Block& f, int axis, const std::array<Block, 3>& edges, int ch, const Geometry& g,
                            bool gradient_normalised) {
  const int C = g.C;
  CutStats stats;
  const size_t n = size_t(C) * C * C;
  std::vector<uint8_t> constraint(n);
  Block patch(n * ch);
  std::vector<int> done;  // line directions already applied
  for (int d = 0; d < 3; ++d) {
    if (d == axis) continue;
    const int b = 3 - axis - d;  // the in-plane axis across which the lines lie
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x) {
          int p[3] = {x, y, z};
          const size_t v = vidx(C, x, y, z);
          const bool high = p[b] >= C - g.h;  // nearer the line at b = C
          int e[3] = {x, y, z};
          e[b] = high ? p[b] - (C - g.h) : p[b] + g.h;
          const float* src = edges[size_t(d)].data() + vidx(C, e[0], e[1], e[2]) * ch;
          std::copy(src, src + ch, patch.data() + v * ch);
          auto dist = [&](int bb, int aa) {
            const bool hi = p[bb] >= C - g.h;
            const float da = float(p[aa]) + 0.5f - float(g.h);
            const float db = float(p[bb]) + 0.5f - (hi ? float(C) : 0.0f);
            return std::sqrt(da * da + db * db);
          };
          const float r = dist(b, axis);
          uint8_t k;
          if (r < g.r0) k = kCutTakeB;
          else {
            bool in_done = false;
            for (int dd : done)
              if (dist(3 - axis - dd, axis) < g.r0) in_done = true;
            k = in_done || r >= g.r1 ? kCutKeepA : kCutFree;
          }
          constraint[v] = k;
        }
    const CutResult cut = graph_cut(f, patch, {C, C, C}, ch, constraint, gradient_normalised);
    for (size_t v = 0; v < n; ++v)
      if (cut.take_b[v]) std::copy(patch.data() + v * ch, patch.data() + (v + 1) * ch, f.data() + v * ch);
    stats.cost += cut.cost;
    stats.pairs += cut.seam_pairs;
    ++stats.cuts;
    done.push_back(d);
  }
  return stats;
}

CubePlan plan_cube(const pack::CubeFaces& faces, const FaceVolumes& fv, int ch, const Geometry& g) {
  const int C = g.C;
  const size_t n = size_t(C) * C * C;
  CubePlan plan;
  const int neg[3] = {faces.neg_x, faces.neg_y, faces.neg_z};
  const int pos[3] = {faces.pos_x, faces.pos_y, faces.pos_z};
  const float c2 = float(C) / 2.0f;
  const float inner = 0.4f;  // inner half-ellipsoid, relative to the outer one (see docs/cubes.md)
  for (int a = 0; a < 3; ++a) {
    const Block& fneg = fv[size_t(a)][size_t(neg[a])];
    const Block& fpos = fv[size_t(a)][size_t(pos[a])];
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
          u[a] = face_u(g, p[a], hi);
          const float* src = (hi ? fpos : fneg).data() + vidx(C, u[0], u[1], u[2]) * ch;
          std::copy(src, src + ch, patch.data() + v * ch);
          auto in_slab = [&](int axis) { return p[axis] < kSlab || p[axis] >= C - kSlab; };
          uint8_t k;
          if (in_slab(a)) k = kCutTakeB;
          else if ((a > 0 && in_slab(0)) || (a > 1 && in_slab(1))) k = kCutKeepA;   // done: keep
          else if ((a < 1 && in_slab(1)) || (a < 2 && in_slab(2))) k = kCutIgnore;  // a later axis rewrites it
          else {
            const float depth = hi ? float(C) - (float(p[a]) + 0.5f) : float(p[a]) + 0.5f;
            const float an = hi ? g.an_pos : g.an_neg;
            float q2 = 0;
            for (int o = 0; o < 3; ++o)
              if (o != a) q2 += (float(p[o]) + 0.5f - c2) * (float(p[o]) + 0.5f - c2);
            const float e = an > 0 ? (depth * depth) / (an * an) + q2 / (g.ap * g.ap) : 2.0f;
            k = e < inner * inner ? kCutTakeB : e < 1.0f ? kCutFree : kCutKeepA;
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
  for (int a = 0; a < 3; ++a) {
    const Block& patch = plan.patch[size_t(a)];
    const CutResult cut = graph_cut(cube, patch, {C, C, C}, ch, plan.constraint[size_t(a)], gradient_normalised);
    for (size_t v = 0; v < n; ++v)
      if (cut.take_b[v]) std::copy(patch.data() + v * ch, patch.data() + (v + 1) * ch, cube.data() + v * ch);
    stats.cost += cut.cost;
    stats.pairs += cut.seam_pairs;
    ++stats.cuts;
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
// their shared edge lines, over all colour pairs and the four quadrants around a line.
double edge_mismatch(const FaceVolumes& fv, int colours, int ch, const Geometry& g) {
  const int C = g.C, h = g.h;
  double sum = 0;
  int64_t count = 0;
  const int r = int(std::ceil(g.r0));
  for (int a1 = 0; a1 < 3; ++a1)
    for (int a2 = a1 + 1; a2 < 3; ++a2) {
      const int d = 3 - a1 - a2;
      for (int c1 = 0; c1 < colours; ++c1)
        for (int c2 = 0; c2 < colours; ++c2) {
          const Block& f1 = fv[size_t(a1)][size_t(c1)];
          const Block& f2 = fv[size_t(a2)][size_t(c2)];
          for (int o1 = -r; o1 < r; ++o1)
            for (int o2 = -r; o2 < r; ++o2) {
              const float dist = std::hypot(float(o1) + 0.5f, float(o2) + 0.5f);
              if (dist >= g.r0 || o1 < -h || o2 < -h || o1 >= C - h || o2 >= C - h) continue;
              for (int w = 0; w < C; ++w) {
                int p1[3], p2[3];
                p1[a1] = o1 + h;                      // f1: plane normal a1, shifted by h
                p1[a2] = o2 < 0 ? o2 + C : o2;        // aligned with the cube holding the voxel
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
    }
  return count ? sum / double(count) : 0.0;
}

}  // namespace cubes_detail

using namespace cubes_detail;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void sample_range(const Volume& s, CubeSet& set) {
  if (s.channels == 3) {
    set.value_min = 0.0f;
    set.value_max = 1.0f;
    return;
  }
  auto [lo, hi] = std::minmax_element(s.data.begin(), s.data.end());
  set.value_min = s.data.empty() ? 0.0f : *lo;
  set.value_max = s.data.empty() ? 1.0f : *hi;
}

struct CubesOutcome {
  std::vector<Block> cubes;
  std::vector<double> error;  // normalised, per cube
  int attempts = 0, cuts = 0;
  double mean_error = 0;
};

// Synthesises every cube from the face volumes, in parallel; per-cube seeds keep it deterministic.
CubesOutcome synthesize_all(const Volume& sample, const FaceVolumes& fv, const CubeSynthesisOptions& o,
                            const Geometry& g, double nat, uint64_t seed) {
  const int count = int(pack::cube_count(uint32_t(o.colours)));
  CubesOutcome out;
  out.cubes.resize(size_t(count));
  out.error.assign(size_t(count), 0.0);
  std::vector<int> attempts(size_t(count), 0), cuts(size_t(count), 0);
  const int max_attempts = std::max(1, o.max_iterations);
  tbb::parallel_for(tbb::blocked_range<int>(0, count), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      SplitMix64 rng(derive_seed(seed, 1000 + uint64_t(i)));
      const CubePlan plan = plan_cube(pack::cube_faces(uint32_t(i), uint32_t(o.colours)), fv, sample.channels, g);
      double best = 1e300;
      for (int t = 0; t < max_attempts; ++t) {
        // Base block: the best of a few random candidates against the face volumes in the cut shells.
        Block cube;
        double best_match = 1e300;
        for (int cand = 0; cand < std::max(1, o.block_candidates); ++cand) {
          Block b = extract(sample, random_origin(rng, sample, o.cube_size), o.cube_size);
          const double m = block_mismatch(b, plan, sample.channels);
          if (m < best_match) {
            best_match = m;
            cube = std::move(b);
          }
        }
        const CutStats st = quilt_cube(cube, plan, sample.channels, g, o.gradient_normalised_cost);
        const double err = st.pairs ? st.cost / double(st.pairs) / (2.0 * nat) : 0.0;
        ++attempts[size_t(i)];
        cuts[size_t(i)] += st.cuts;
        if (err < best) {
          best = err;
          out.cubes[size_t(i)] = std::move(cube);
        }
        if (best < double(o.error_threshold)) break;
      }
      out.error[size_t(i)] = best;
    }
  });
  for (int i = 0; i < count; ++i) {
    out.attempts += attempts[size_t(i)];
    out.cuts += cuts[size_t(i)];
    out.mean_error += out.error[size_t(i)] / count;
  }
  return out;
}

FaceVolumes random_face_volumes(const Volume& sample, int colours, int C, SplitMix64& rng,
                                std::vector<Origin>* origins) {
  FaceVolumes fv;
  for (int a = 0; a < 3; ++a) {
    fv[size_t(a)].resize(size_t(colours));
    for (int c = 0; c < colours; ++c) {
      const Origin o = random_origin(rng, sample, C);
      if (origins) origins->push_back(o);
      fv[size_t(a)][size_t(c)] = extract(sample, o, C);
    }
  }
  return fv;
}

}  // namespace

Result<CubeSet> synthesize_cubes(const Volume& sample, const CubeSynthesisOptions& o, CubeReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (Status st = check_sample(sample, o.cube_size, o.colours); !st) return std::move(st).error();
  const int C = o.cube_size, ch = sample.channels, k = o.colours;
  const Geometry g = make_geometry(C);
  const double nat = neighbour_mean(sample);
  CubeReport rep;

  SplitMix64 rng(derive_seed(o.seed, 1));
  std::vector<Origin> origins;
  FaceVolumes fv = random_face_volumes(sample, k, C, rng, &origins);
  rep.seconds_face_volumes = seconds_since(t0);

  CubesOutcome best;
  double best_es = 1e300;
  if (o.edges == EdgeMode::factor) {
    // E_s = p_i E_i + p_e E_e with p = inverse cut-path sizes: both terms become means per pair.
    const auto tf = std::chrono::steady_clock::now();
    const int trials = std::max(1, o.factor_trials);
    for (int trial = 0; trial < trials; ++trial) {
      SplitMix64 trng(derive_seed(o.seed, 100 + uint64_t(trial)));
      std::vector<Origin> torigins;
      FaceVolumes tfv = random_face_volumes(sample, k, C, trng, &torigins);
      double ee = edge_mismatch(tfv, k, ch, g) / nat;
      for (int sweep = 0; sweep < 2; ++sweep)
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < k; ++c)
            for (int cand = 0; cand < std::max(0, o.factor_candidates); ++cand) {
              const Origin org = random_origin(trng, sample, C);
              Block cand_block = extract(sample, org, C);
              // Flat blocks would win on edge error alone and leave textureless cubes: skip them.
              if (block_activity(cand_block, C, ch) < 0.5 * nat) continue;
              Block keep = std::move(tfv[size_t(a)][size_t(c)]);
              tfv[size_t(a)][size_t(c)] = std::move(cand_block);
              const double e = edge_mismatch(tfv, k, ch, g) / nat;
              if (e < ee) {
                ee = e;
                torigins[size_t(a * k + c)] = org;
              } else {
                tfv[size_t(a)][size_t(c)] = std::move(keep);
              }
            }
      const auto tc = std::chrono::steady_clock::now();
      CubesOutcome outcome = synthesize_all(sample, tfv, o, g, nat, derive_seed(o.seed, 200 + uint64_t(trial)));
      rep.seconds_cubes += seconds_since(tc);
      rep.attempts += outcome.attempts;
      rep.graph_cuts += outcome.cuts;
      const double es = outcome.mean_error + ee;
      if (es < best_es) {
        best_es = es;
        best = std::move(outcome);
        fv = std::move(tfv);
        origins = torigins;
        rep.edge_error = ee;
      }
    }
    rep.seconds_face_volumes += seconds_since(tf) - rep.seconds_cubes;
  } else {
    if (o.edges == EdgeMode::volumes) {
      const auto te = std::chrono::steady_clock::now();
      std::array<Block, 3> edges;
      for (int d = 0; d < 3; ++d) {
        const Origin org = random_origin(rng, sample, C);
        rep.edge_volume_origins.push_back(org);
        edges[size_t(d)] = extract(sample, org, C);
      }
      const Origin corner_origin = random_origin(rng, sample, C);
      rep.edge_volume_origins.push_back(corner_origin);
      const Block corner = extract(sample, corner_origin, C);
      for (int d = 0; d < 3; ++d)
        rep.graph_cuts += apply_corner_volume(edges[size_t(d)], d, corner, ch, g, o.gradient_normalised_cost).cuts;
      std::vector<CutStats> stats(size_t(3 * k));
      tbb::parallel_for(0, 3 * k, [&](int slot) {
        stats[size_t(slot)] = apply_edge_volumes(fv[size_t(slot / k)][size_t(slot % k)], slot / k, edges, ch, g,
                                                 o.gradient_normalised_cost);
      });
      for (const CutStats& s : stats) rep.graph_cuts += s.cuts;
      rep.seconds_edge_volumes = seconds_since(te);
    }
    rep.edge_error = edge_mismatch(fv, k, ch, g) / nat;
    const auto tc = std::chrono::steady_clock::now();
    best = synthesize_all(sample, fv, o, g, nat, derive_seed(o.seed, 200));
    rep.seconds_cubes = seconds_since(tc);
    rep.attempts += best.attempts;
    rep.graph_cuts += best.cuts;
    best_es = best.mean_error + rep.edge_error;
  }
  rep.face_volume_origins = origins;
  rep.cut_error = best.mean_error;
  rep.cube_cut_error = best.error;
  rep.weighted_error = best_es;

  CubeSet set;
  set.cube_size = C;
  set.channels = ch;
  set.colours = k;
  sample_range(sample, set);
  const size_t per = size_t(C) * C * C * ch;
  set.texels.resize(per * best.cubes.size());
  for (size_t i = 0; i < best.cubes.size(); ++i) std::copy(best.cubes[i].begin(), best.cubes[i].end(), set.texels.begin() + ptrdiff_t(i * per));
  if (o.sharpen > 0) {
    const auto ts = std::chrono::steady_clock::now();
    sharpen_cubes(set, o.sharpen);
    rep.seconds_sharpen = seconds_since(ts);
  }
  rep.seconds_total = seconds_since(t0);
  if (report) *report = std::move(rep);
  return set;
}

Result<CubeSet> naive_cubes(const Volume& sample, int cube_size, int colours, uint64_t seed) {
  if (Status st = check_sample(sample, cube_size, colours); !st) return std::move(st).error();
  CubeSet set;
  set.cube_size = cube_size;
  set.channels = sample.channels;
  set.colours = colours;
  sample_range(sample, set);
  SplitMix64 rng(derive_seed(seed, 7));
  for (int i = 0; i < set.cube_count(); ++i) {
    const Block b = extract(sample, random_origin(rng, sample, cube_size), cube_size);
    set.texels.insert(set.texels.end(), b.begin(), b.end());
  }
  return set;
}

void sharpen_cubes(CubeSet& set, float amount) {
  const int C = set.cube_size, ch = set.channels;
  if (C <= 0 || amount == 0.0f) return;
  const size_t n = set.cube_voxels();
  tbb::parallel_for(0, set.cube_count(), [&](int i) {
    float* cube = set.cube(i);
    std::vector<float> src(cube, cube + n * ch);
    std::vector<double> mean_before(size_t(ch), 0.0), mean_after(size_t(ch), 0.0);
    for (size_t v = 0; v < n; ++v)
      for (int k = 0; k < ch; ++k) mean_before[size_t(k)] += src[v * ch + k];
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x) {
          const size_t v = size_t((z * C + y) * C + x);
          for (int k = 0; k < ch; ++k) {
            double blur = 0;
            int m = 0;
            for (int dz = -1; dz <= 1; ++dz)
              for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                  const int xx = std::clamp(x + dx, 0, C - 1), yy = std::clamp(y + dy, 0, C - 1),
                            zz = std::clamp(z + dz, 0, C - 1);
                  blur += src[size_t((zz * C + yy) * C + xx) * ch + k];
                  ++m;
                }
            blur /= m;
            cube[v * ch + k] = float(src[v * ch + k] + amount * (src[v * ch + k] - blur));
          }
        }
    for (size_t v = 0; v < n; ++v)
      for (int k = 0; k < ch; ++k) mean_after[size_t(k)] += cube[v * ch + k];
    for (size_t v = 0; v < n; ++v)
      for (int k = 0; k < ch; ++k) {
        float x = cube[v * ch + k] + float((mean_before[size_t(k)] - mean_after[size_t(k)]) / double(n));
        if (ch == 3) x = std::clamp(x, 0.0f, 1.0f);
        cube[v * ch + k] = x;
      }
  });
}

}  // namespace limner
