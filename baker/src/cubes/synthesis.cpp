// Wang cube synthesis (paper 4.1, 4.2): distinct sample blocks for the face, edge and corner
// volumes and for every cube's base; the corner volume quilted into the edge volumes, the edge
// volumes into the face volumes, the face volumes into each cube through cuts restricted to thin
// half-ellipsoids; rounds with new base blocks until every cube's cut error is below the
// threshold. See docs/cubes.md.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

#include "cubes_internal.h"
#include "limner/cubes.h"
#include "small_helpers.h"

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
  return make_error(Errc::invalid_argument, "--edges must be volumes, factor or none, got '" + std::string(name) + "'");
}

using namespace cubes_detail;

namespace {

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
  std::vector<Origin> base;   // base block origin, per cube
  int attempts = 0, cuts = 0, rounds = 0, over_threshold = 0;
  double mean_error = 0, threshold = 0;
};

// Base blocks for the cubes in `todo`, in order: the best match of a few distinct candidates.
void choose_bases(const Volume& sample, const std::vector<CubePlan>& plans, const std::vector<int>& todo,
                  const CubeSynthesisOptions& o, double nat, uint64_t seed, BlockPicker& picker,
                  std::vector<Origin>& chosen) {
  for (int i : todo) {
    SplitMix64 rng(derive_seed(seed, uint64_t(i)));
    const std::vector<Origin> candidates = picker.draw(rng, std::max(1, o.block_candidates));
    // The best match among blocks as rough as the sample: matching alone prefers flat blocks,
    // whose smooth interiors would leave every cube's face bands looking rougher than its core.
    double best = 1e300;
    for (const Origin& c : candidates) {
      const Block b = extract(sample, c, o.cube_size);
      const double activity = block_activity(b, o.cube_size, sample.channels) / nat;
      const double typical = std::max(0.0, std::fabs(std::log(activity)) - std::log(1.15));
      const double m = block_mismatch(b, plans[size_t(i)], sample.channels) * (1.0 + 8.0 * typical);
      if (m < best) best = m, chosen[size_t(i)] = c;
    }
    picker.take(chosen[size_t(i)]);
  }
}

// Synthesises every cube from the face volumes. Base blocks are chosen in order (so they stay
// distinct), the cuts run in parallel; per-cube seeds keep it deterministic for any thread count.
CubesOutcome synthesize_all(const Volume& sample, const FaceVolumes& fv, const CubeSynthesisOptions& o,
                            const Geometry& g, double nat, uint64_t seed, BlockPicker picker) {
  const int count = int(pack::cube_count(uint32_t(o.colours)));
  CubesOutcome out;
  out.cubes.resize(size_t(count));
  out.error.assign(size_t(count), 1e300);
  out.base.resize(size_t(count));
  std::vector<CubePlan> plans(static_cast<size_t>(count));
  tbb::parallel_for(0, count, [&](int i) {
    plans[size_t(i)] = plan_cube(pack::cube_faces(uint32_t(i), uint32_t(o.colours)), fv, sample.channels, g,
                                 derive_seed(seed, 500 + uint64_t(i)));
  });
  std::vector<int> todo(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) todo[size_t(i)] = i;
  std::vector<Origin> chosen(static_cast<size_t>(count));
  for (int round = 0; round < std::max(1, o.max_iterations) && !todo.empty(); ++round) {
    choose_bases(sample, plans, todo, o, nat, derive_seed(seed, 1000 + uint64_t(round)), picker, chosen);
    std::vector<int> cuts(todo.size(), 0);
    tbb::parallel_for(size_t(0), todo.size(), [&](size_t t) {
      const int i = todo[t];
      Block cube = extract(sample, chosen[size_t(i)], o.cube_size);
      const CutStats st = quilt_cube(cube, plans[size_t(i)], sample.channels, g, o.gradient_normalised_cost);
      const double err = st.pairs ? st.cost / double(st.pairs) / (2.0 * nat) : 0.0;
      cuts[t] = st.cuts;
      if (err < out.error[size_t(i)]) {
        out.error[size_t(i)] = err;
        out.cubes[size_t(i)] = std::move(cube);
        out.base[size_t(i)] = chosen[size_t(i)];
      }
    });
    out.attempts += int(todo.size());
    for (int c : cuts) out.cuts += c;
    ++out.rounds;
    // The threshold is relative to the first round's median cut error: seams between unrelated
    // blocks of a high-contrast CT cost several times those of an MRI, so an absolute one is
    // either never reached or always; relative, it sends the outlier cubes back for new bases.
    if (round == 0) {
      std::vector<double> sorted = out.error;
      std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
      out.threshold = double(o.error_threshold) * sorted[sorted.size() / 2];
    }
    std::vector<int> next;
    for (int i : todo)
      if (out.error[size_t(i)] > out.threshold) next.push_back(i);
    todo = std::move(next);
  }
  out.over_threshold = int(todo.size());
  for (int i = 0; i < count; ++i) out.mean_error += out.error[size_t(i)] / count;
  return out;
}

std::vector<double> channel_means(const Volume& sample) {
  std::vector<double> mean(size_t(sample.channels), 0.0);
  const size_t n = sample.data.size() / size_t(sample.channels);
  for (size_t v = 0; v < n; ++v)
    for (int c = 0; c < sample.channels; ++c) mean[size_t(c)] += sample.data[v * size_t(sample.channels) + size_t(c)];
  for (double& m : mean) m /= double(std::max<size_t>(1, n));
  return mean;
}

// Each channel's values at a few quantiles, from the 2nd to the 98th percentile.
constexpr std::array<double, 7> kProfileQuantiles{0.02, 0.1, 0.25, 0.5, 0.75, 0.9, 0.98};

std::vector<double> quantile_profile(const float* values, size_t voxels, int ch) {
  std::vector<double> out;
  std::vector<float> v(voxels);
  for (int c = 0; c < ch; ++c) {
    for (size_t i = 0; i < voxels; ++i) v[i] = values[i * size_t(ch) + size_t(c)];
    for (double q : kProfileQuantiles) {
      auto k = v.begin() + ptrdiff_t(double(voxels - 1) * q);
      std::nth_element(v.begin(), k, v.end());
      out.push_back(*k);
    }
  }
  return out;
}

// Of a few distinct candidates, the block whose value distribution is most like the sample's
// (the quantile profiles closest): face volumes show on every cube of their colour, so a rare
// feature in one (a white vessel in tissue) would repeat as a lattice, and a plain one would
// leave a plain band at every cube face; the representative block shows neither.
Origin typical_block(const Volume& sample, int C, SplitMix64& rng, BlockPicker& picker,
                     const std::vector<double>& profile) {
  constexpr int kCandidates = 12;
  const int ch = sample.channels;
  Origin best{};
  double best_score = 1e300;
  for (const Origin& o : picker.draw(rng, kCandidates)) {
    const Block b = extract(sample, o, C);
    const std::vector<double> p = quantile_profile(b.data(), b.size() / size_t(ch), ch);
    double score = 0;
    for (size_t i = 0; i < p.size(); ++i) score += std::fabs(p[i] - profile[i]);
    if (score < best_score) best_score = score, best = o;
  }
  picker.take(best);
  return best;
}

// Of many candidates, the block whose voxels near its centre line along `direction` (0..2), or
// near its centre point (3), are closest to the sample's mean: one edge volume per direction and
// one corner volume show at every cube edge and corner, so any feature there repeats as a grid of
// dots in every slice; the plainest of them shows least.
Origin plain_block(const Volume& sample, int C, int direction, SplitMix64& rng, BlockPicker& picker,
                   const std::vector<double>& mean) {
  constexpr int kCandidates = 48;
  constexpr float kRadius = 3.0f;
  const int ch = sample.channels;
  const float centre = float(C) / 2;
  Origin best{};
  double best_score = 1e300;
  for (const Origin& o : picker.draw(rng, kCandidates)) {
    const Block b = extract(sample, o, C);
    double sum = 0;
    int64_t count = 0;
    for (int z = 0; z < C; ++z)
      for (int y = 0; y < C; ++y)
        for (int x = 0; x < C; ++x) {
          const float p[3] = {float(x) + 0.5f - centre, float(y) + 0.5f - centre, float(z) + 0.5f - centre};
          float r2 = 0;
          for (int a = 0; a < 3; ++a)
            if (a != direction) r2 += p[a] * p[a];
          if (r2 > kRadius * kRadius) continue;
          const size_t v = (size_t(z) * size_t(C) + size_t(y)) * size_t(C) + size_t(x);
          for (int c = 0; c < ch; ++c) sum += std::pow(b[v * size_t(ch) + size_t(c)] - mean[size_t(c)], 2);
          ++count;
        }
    const double score = sum / double(std::max<int64_t>(1, count));
    if (score < best_score) best_score = score, best = o;
  }
  picker.take(best);
  return best;
}

FaceVolumes random_face_volumes(const Volume& sample, int colours, int C, SplitMix64& rng, BlockPicker* picker,
                                std::vector<Origin>* origins) {
  FaceVolumes fv;
  const std::vector<double> profile =
      picker ? quantile_profile(sample.data.data(), sample.data.size() / size_t(sample.channels), sample.channels)
             : std::vector<double>{};
  for (int a = 0; a < 3; ++a) {
    fv[size_t(a)].resize(size_t(colours));
    for (int c = 0; c < colours; ++c) {
      Origin o = random_origin(rng, sample, C);
      if (picker) o = typical_block(sample, C, rng, *picker, profile);
      if (origins) origins->push_back(o);
      fv[size_t(a)][size_t(c)] = extract(sample, o, C);
    }
  }
  return fv;
}

double largest_base_overlap(const std::vector<Origin>& base, int C) {
  double worst = 0;
  for (size_t i = 0; i < base.size(); ++i)
    for (size_t j = 0; j < i; ++j) worst = std::max(worst, block_overlap(base[i], base[j], C));
  return worst;
}

}  // namespace

Result<CubeSet> synthesize_cubes(const Volume& sample, const CubeSynthesisOptions& o, CubeReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (Status st = check_sample(sample, o.cube_size, o.colours); !st) return std::move(st).error();
  const int C = o.cube_size, ch = sample.channels, k = o.colours;
  const double nat = neighbour_mean(sample);
  const Geometry g = make_geometry(o, nat);
  CubeReport rep;

  SplitMix64 rng(derive_seed(o.seed, 1));
  BlockPicker picker(sample, C);
  std::vector<Origin> origins;
  FaceVolumes fv = random_face_volumes(sample, k, C, rng, &picker, &origins);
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
      FaceVolumes tfv = random_face_volumes(sample, k, C, trng, nullptr, &torigins);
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
      BlockPicker tpicker(sample, C);
      for (const Origin& org : torigins) tpicker.take(org);
      const auto tc = std::chrono::steady_clock::now();
      CubesOutcome outcome =
          synthesize_all(sample, tfv, o, g, nat, derive_seed(o.seed, 200 + uint64_t(trial)), tpicker);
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
      std::array<Block, 4> blocks;  // edge volumes of line directions x, y, z, then the corner volume
      const std::vector<double> mean = channel_means(sample);
      for (int d = 0; d < 4; ++d) {
        Block& b = blocks[size_t(d)];
        const Origin org = plain_block(sample, C, d, rng, picker, mean);
        rep.edge_volume_origins.push_back(org);
        b = extract(sample, org, C);
      }
      std::array<Block, 3> edges{std::move(blocks[0]), std::move(blocks[1]), std::move(blocks[2])};
      for (int d = 0; d < 3; ++d)
        rep.graph_cuts += apply_corner_volume(edges[size_t(d)], d, blocks[3], ch, g, o.gradient_normalised_cost).cuts;
      std::vector<CutStats> stats(size_t(3 * k));
      tbb::parallel_for(0, 3 * k, [&](int slot) {
        stats[size_t(slot)] = apply_edge_volumes(fv[size_t(slot / k)][size_t(slot % k)], slot / k, edges, ch, g,
                                                 o.gradient_normalised_cost, derive_seed(o.seed, 300 + uint64_t(slot)));
      });
      for (const CutStats& s : stats) rep.graph_cuts += s.cuts;
      rep.seconds_edge_volumes = seconds_since(te);
    }
    rep.edge_error = edge_mismatch(fv, k, ch, g) / nat;
    const auto tc = std::chrono::steady_clock::now();
    best = synthesize_all(sample, fv, o, g, nat, derive_seed(o.seed, 200), picker);
    rep.seconds_cubes = seconds_since(tc);
    rep.attempts += best.attempts;
    rep.graph_cuts += best.cuts;
    best_es = best.mean_error + rep.edge_error;
  }
  rep.rounds = best.rounds;
  rep.cubes_over_threshold = best.over_threshold;
  rep.error_threshold = best.threshold;
  rep.base_overlap_max = largest_base_overlap(best.base, C);
  rep.base_block_origins = best.base;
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
  for (size_t i = 0; i < best.cubes.size(); ++i)
    std::copy(best.cubes[i].begin(), best.cubes[i].end(), set.texels.begin() + ptrdiff_t(i * per));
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
