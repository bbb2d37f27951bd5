// Solid synthesis by neighbourhood matching on the three axis-aligned slices (Kopf et al. 2007),
// with k-coherence search (Tong et al. 2002, as in Dong et al. 2008): after the coarsest level's
// k-d tree search, each voxel's candidates are its neighbours' matches, shifted, and their most
// similar example neighbourhoods.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "limner/solid.h"
#include "small_helpers.h"
#include "solid/solid_internal.h"

namespace limner {
namespace {

using namespace solid;

// The slice through a voxel orthogonal to `axis`: its in-plane axes, as the example's (x, y).
constexpr int kU[3] = {1, 0, 0};
constexpr int kW[3] = {2, 2, 1};

// For voxels whose in-plane coordinates are even (Kopf et al.: a sparse set whose neighbourhoods
// still overlap), per axis, the matched example centre and its squared distance.
struct Matches {
  std::array<std::vector<uint32_t>, 3> centre;  // index into ExampleLevel::centres
  std::array<std::vector<float>, 3> distance2;
  void reset(int64_t voxels) {
    for (int a = 0; a < 3; ++a)
      centre[size_t(a)].assign(size_t(voxels), 0), distance2[size_t(a)].assign(size_t(voxels), 0);
  }
};

bool on_sparse_grid(int axis, const int64_t p[3]) { return p[kU[axis]] % 2 == 0 && p[kW[axis]] % 2 == 0; }

float distance2(const float* a, const float* b, int dims) {
  float s = 0;
  for (int d = 0; d < dims; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return s;
}

// The centre `pixel` shifted by (-du, -dw), if that is a centre.
int32_t shifted_centre(const ExampleLevel& e, uint32_t centre, int du, int dw) {
  const int W = e.colour.width;
  const int x = int(e.centres[centre] % uint32_t(W)) - du, y = int(e.centres[centre] / uint32_t(W)) - dw;
  if (x < 0 || y < 0 || x >= W || y >= e.colour.height) return -1;
  return e.centre_of_pixel[size_t(y) * size_t(W) + size_t(x)];
}

struct SearchInput {
  const ExampleLevel& e;
  const Grid& s;
  const Grid* guide;
  const Matches* previous;  // candidates from these (same level), or none
  bool use_tree;            // also the k-d tree's answer
  float eps;
};

// v in [-n, 2n) into [0, n).
int64_t wrap_once(int64_t v, int64_t n) { return v < 0 ? v + n : v >= n ? v - n : v; }

double search(const SearchInput& in, Matches& m, int64_t& searches) {
  const ExampleLevel& e = in.e;
  const Grid& s = in.s;
  const int n = e.neighbourhood, raw_dims = n * n * kColour, D = e.dims, T = e.tree_dims();
  m.reset(s.voxels());
  std::vector<double> energy(size_t(s.dims[2]), 0.0);
  std::vector<int64_t> count(size_t(s.dims[2]), 0);
  tbb::parallel_for(int64_t(0), s.dims[2], [&](int64_t z) {
    std::vector<float> raw(static_cast<size_t>(raw_dims)), query(static_cast<size_t>(D)), tq(static_cast<size_t>(T));
    for (int64_t y = 0; y < s.dims[1]; ++y)
      for (int64_t x = 0; x < s.dims[0]; ++x)
        for (int a = 0; a < 3; ++a) {
          const int64_t p[3] = {x, y, z};
          if (!on_sparse_grid(a, p)) continue;
          // Offsets of at most h + 2 (the neighbourhood, and the candidates' shifts of 2) wrap by
          // one period at most: no modulo per tap.
          const int u = kU[a], w = kW[a];
          auto voxel = [&](int i, int j) {
            int64_t q[3] = {x, y, z};
            q[u] = wrap_once(q[u] + i, s.dims[size_t(u)]), q[w] = wrap_once(q[w] + j, s.dims[size_t(w)]);
            return q[0] + s.dims[0] * (q[1] + s.dims[1] * q[2]);
          };
          gather_neighbourhood(
              n, [&](int i, int j) { return s.values.data() + size_t(voxel(i, j)) * kColour; }, raw.data());
          e.make_vector(raw.data(), in.guide ? in.guide->values[size_t(voxel(0, 0))] : 0.0f, query.data());
          float best_d = INFINITY;
          uint32_t best = 0;
          auto consider = [&](uint32_t c) {
            for (int k = 0; k < kCoherentSet; ++k) {
              const uint32_t cand = e.coherent[size_t(c) * kCoherentSet + size_t(k)];
              const float d = distance2(query.data(), e.vectors.data() + size_t(cand) * size_t(D), D);
              if (d < best_d) best_d = d, best = cand;
            }
          };
          if (in.use_tree) {
            e.tree_vector(query.data(), tq.data());
            float ignored = 0;
            consider(e.tree->nearest(tq.data(), in.eps, ignored));
          }
          if (in.previous)
            for (int dw = -2; dw <= 2; dw += 2)
              for (int du = -2; du <= 2; du += 2) {
                const size_t nv = size_t(voxel(du, dw));
                const int32_t c = shifted_centre(e, in.previous->centre[size_t(a)][nv], du, dw);
                if (c >= 0) consider(uint32_t(c));
              }
          const size_t v = size_t(s.wrap_index(x, y, z));
          m.centre[size_t(a)][v] = best;
          m.distance2[size_t(a)][v] = best_d;
          energy[size_t(z)] += best_d;
          ++count[size_t(z)];
        }
  });
  double total = 0;
  int64_t queries = 0;
  for (size_t z = 0; z < energy.size(); ++z) total += energy[z], queries += count[z];
  searches += queries;
  return total / double(std::max<int64_t>(1, queries));
}

// The next finer level's starting matches: each coarse match's pixel, doubled, at the voxel's
// offset within its parent.
Matches inherit(const Matches& coarse, const ExampleLevel& ce, const Grid& cs, const ExampleLevel& fe, const Grid& fs) {
  Matches m;
  m.reset(fs.voxels());
  const int h = fe.neighbourhood / 2, W = fe.colour.width, H = fe.colour.height, cW = ce.colour.width;
  tbb::parallel_for(int64_t(0), fs.dims[2], [&](int64_t z) {
    for (int64_t y = 0; y < fs.dims[1]; ++y)
      for (int64_t x = 0; x < fs.dims[0]; ++x)
        for (int a = 0; a < 3; ++a) {
          const int64_t p[3] = {x, y, z};
          if (!on_sparse_grid(a, p)) continue;
          int64_t q[3] = {x / 2, y / 2, z / 2};
          const int du = int(q[kU[a]] % 2), dw = int(q[kW[a]] % 2);
          q[kU[a]] -= du, q[kW[a]] -= dw;
          const uint32_t pixel = ce.centres[coarse.centre[size_t(a)][size_t(cs.wrap_index(q[0], q[1], q[2]))]];
          const int fx = std::clamp(2 * (int(pixel % uint32_t(cW)) + du) + int(p[kU[a]] % 2), h, W - h - 1);
          const int fy = std::clamp(2 * (int(pixel / uint32_t(cW)) + dw) + int(p[kW[a]] % 2), h, H - h - 1);
          const int32_t c = fe.centre_of_pixel[size_t(fy) * size_t(W) + size_t(fx)];
          m.centre[size_t(a)][size_t(fs.wrap_index(x, y, z))] = c >= 0 ? uint32_t(c) : 0;
        }
  });
  return m;
}

// Every voxel becomes the weighted mean of the example pixels that the matched neighbourhoods
// covering it place there, weighted by |distance|^(r-2) and down-weighted where the solid
// already has more of that colour than the example.
//
// Each match's weight and pixel, and each example pixel's histogram penalty, are computed once
// (a match covers n^2 voxels); the sums run in the same order as the plain per-voxel loop.
void optimise(const ExampleLevel& e, Grid& s, const Matches& m, const SolidOptions& o) {
  const int h = e.neighbourhood / 2, W = e.colour.width;
  const ColourHistogram solid_histogram = colour_histogram(s.values.data(), size_t(s.voxels()), kColour);
  ColourHistogram excess{};
  for (size_t b = 0; b < excess.size(); ++b) excess[b] = std::max(0.0f, solid_histogram[b] - e.histogram[b]);
  const size_t pixels = size_t(W) * size_t(e.colour.height);
  std::vector<float> penalty(pixels);
  for (size_t p = 0; p < pixels; ++p) {
    const float* colour = e.colour.values.data() + p * kColour;
    float sum = 0;
    for (int ch = 0; ch < kColour; ++ch)
      sum += excess[size_t(ch * kHistogramBins + std::clamp(int(colour[ch] * kHistogramBins), 0, kHistogramBins - 1))];
    penalty[p] = sum;
  }
  const float exponent = 0.5f * (o.robust_power - 2.0f);
  std::array<std::vector<float>, 3> match_weight;  // per axis and sparse voxel: |distance|^(r-2)
  std::array<std::vector<uint32_t>, 3> match_pixel;
  for (int a = 0; a < 3; ++a) {
    match_weight[size_t(a)].resize(size_t(s.voxels()));
    match_pixel[size_t(a)].resize(size_t(s.voxels()));
    tbb::parallel_for(int64_t(0), s.voxels(), [&](int64_t v) {
      match_weight[size_t(a)][size_t(v)] = std::pow(m.distance2[size_t(a)][size_t(v)] + 1e-6f, exponent);
      match_pixel[size_t(a)][size_t(v)] = e.centres[m.centre[size_t(a)][size_t(v)]];
    });
  }
  std::vector<float> next(s.values.size());
  tbb::parallel_for(int64_t(0), s.dims[2], [&](int64_t z) {
    for (int64_t y = 0; y < s.dims[1]; ++y)
      for (int64_t x = 0; x < s.dims[0]; ++x) {
        double sum[kColour] = {0, 0, 0}, weight = 0;
        // The candidates, for the discrete choice: the predicted colour nearest the weighted mean.
        const float* candidates[3 * 11 * 11];
        int candidate_count = 0;
        for (int a = 0; a < 3; ++a) {
          const int u = kU[a], w = kW[a];
          int64_t c[3] = {x, y, z};
          for (int j = -h; j <= h; ++j) {
            c[w] = wrap_once((w == 0 ? x : w == 1 ? y : z) - j, s.dims[size_t(w)]);
            if (c[w] % 2 != 0) continue;
            for (int i = -h; i <= h; ++i) {
              c[u] = wrap_once((u == 0 ? x : u == 1 ? y : z) - i, s.dims[size_t(u)]);
              if (c[u] % 2 != 0) continue;
              const size_t cv = size_t(c[0] + s.dims[0] * (c[1] + s.dims[1] * c[2]));
              const uint32_t pixel = match_pixel[size_t(a)][cv];
              const ptrdiff_t at = ptrdiff_t(pixel) + ptrdiff_t(j) * W + i;
              const float* colour = e.colour.values.data() + size_t(at) * kColour;
              const double wt = match_weight[size_t(a)][cv] / (1.0 + o.histogram_weight * penalty[size_t(at)]);
              for (int ch = 0; ch < kColour; ++ch) sum[ch] += wt * colour[ch];
              weight += wt;
              candidates[candidate_count++] = colour;
            }
          }
        }
        float mean[kColour];
        for (int ch = 0; ch < kColour; ++ch) mean[ch] = float(sum[ch] / std::max(weight, 1e-30));
        float* out = next.data() + size_t(s.wrap_index(x, y, z)) * kColour;
        if (!o.discrete || candidate_count == 0) {
          std::copy_n(mean, kColour, out);
          continue;
        }
        float best_d = INFINITY;
        const float* best = candidates[0];
        for (int k = 0; k < candidate_count; ++k) {
          const float d = distance2(candidates[k], mean, kColour);
          if (d < best_d) best_d = d, best = candidates[k];
        }
        std::copy_n(best, kColour, out);
      }
  });
  s.values = std::move(next);
}

// Each channel remapped monotonically onto the example's distribution of that channel (exact
// quantile matching): the averaging of the optimisation pulls colours to the middle, and the
// next search then finds flatter neighbourhoods still; this keeps the example's contrast.
void match_histograms(const ExampleLevel& e, Grid& s) {
  const size_t count = size_t(s.voxels()), pixels = e.colour.values.size() / kColour;
  std::vector<uint32_t> order(count);
  std::vector<float> target(pixels);
  for (int ch = 0; ch < kColour; ++ch) {
    for (size_t p = 0; p < pixels; ++p) target[p] = e.colour.values[p * kColour + size_t(ch)];
    std::sort(target.begin(), target.end());
    for (size_t v = 0; v < count; ++v) order[v] = uint32_t(v);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return s.values[size_t(a) * kColour + size_t(ch)] < s.values[size_t(b) * kColour + size_t(ch)];
    });
    for (size_t r = 0; r < count; ++r)
      s.values[size_t(order[r]) * kColour + size_t(ch)] =
          target[std::min(pixels - 1, (r * pixels + pixels / 2) / count)];
  }
}

Status check_example_options(const Image& example, const SolidOptions& o) {
  if (o.levels < 1 || o.levels > 6) return make_error(Errc::invalid_argument, "solid: levels must be 1..6");
  if (o.neighbourhood < 3 || o.neighbourhood % 2 == 0 || o.neighbourhood > 11)
    return make_error(Errc::invalid_argument, "solid: the neighbourhood must be odd, 3..11");
  if (o.pca_dims < 1 || o.pca_dims > 64) return make_error(Errc::invalid_argument, "solid: pca_dims must be 1..64");
  if ((example.width >> (o.levels - 1)) < 2 * o.neighbourhood ||
      (example.height >> (o.levels - 1)) < 2 * o.neighbourhood)
    return make_error(Errc::bad_input, "solid: the example (" + std::to_string(example.width) + "x" +
                                           std::to_string(example.height) + " pixels) is too small for " +
                                           std::to_string(o.levels) + " levels of " + std::to_string(o.neighbourhood) +
                                           "-pixel neighbourhoods");
  if (!o.example_guide.empty() && o.example_guide.size() != size_t(example.width) * size_t(example.height))
    return make_error(Errc::invalid_argument, "solid: the example guide has the wrong size (one value per pixel)");
  return {};
}

Status check_solid_options(const PreparedExample::Levels& e, const SolidOptions& o) {
  if (o.levels != e.levels || o.neighbourhood != e.neighbourhood || o.pca_dims != e.pca_dims ||
      o.guide_weight != e.guide_weight || o.example_guide.empty() == e.guided)
    return make_error(Errc::invalid_argument,
                      "solid: the options differ from those the example was prepared with (levels, "
                      "neighbourhood, pca_dims, guide)");
  if (o.iterations.empty()) return make_error(Errc::invalid_argument, "solid: no iterations");
  const int64_t coarse = int64_t(1) << (o.levels - 1);
  for (size_t a = 0; a < 3; ++a)
    if (o.size[a] % coarse != 0 || o.size[a] / coarse < o.neighbourhood)
      return make_error(Errc::invalid_argument, "solid: size " + std::to_string(o.size[a]) + " along " + "xyz"[a] +
                                                    " does not halve " + std::to_string(o.levels - 1) +
                                                    " times into at least " + std::to_string(o.neighbourhood) +
                                                    " voxels");
  if (e.guided != !o.solid_guide.empty() ||
      (e.guided && o.solid_guide.size() != size_t(o.size[0] * o.size[1] * o.size[2])))
    return make_error(Errc::invalid_argument,
                      "solid: a guide has the wrong size (one value per example pixel and per voxel)");
  return {};
}

// A random start at the coarsest level; guided, each voxel takes the best of 16 random example
// pixels by guide value.
Grid initial_solid(const ExampleLevel& e, std::array<int64_t, 3> dims, const Grid* guide, uint64_t seed) {
  Grid s;
  s.dims = dims, s.channels = kColour;
  s.values.resize(size_t(s.voxels()) * kColour);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, e.centres.size() - 1);
  for (int64_t v = 0; v < s.voxels(); ++v) {
    uint32_t best = e.centres[pick(rng)];
    if (guide) {
      float best_d = INFINITY;
      for (int k = 0; k < 16; ++k) {
        const uint32_t c = e.centres[pick(rng)];
        const float d = std::abs(e.guide.values[c] - guide->values[size_t(v)]);
        if (d < best_d) best_d = d, best = c;
      }
    }
    std::copy_n(e.colour.values.data() + size_t(best) * kColour, kColour, s.values.data() + size_t(v) * kColour);
  }
  return s;
}

// The solid guide's pyramid, finest first.
std::vector<Grid> solid_guide_pyramid(const SolidOptions& o) {
  std::vector<Grid> levels;
  if (o.solid_guide.empty()) return levels;
  levels.push_back(Grid{o.size, 1, o.solid_guide});
  for (int l = 1; l < o.levels; ++l) levels.push_back(half_grid(levels.back()));
  return levels;
}

}  // namespace

PreparedExample::PreparedExample(std::unique_ptr<Levels> levels) : levels_(std::move(levels)) {}
PreparedExample::~PreparedExample() = default;

Result<std::shared_ptr<const PreparedExample>> prepare_example(const Image& example, const SolidOptions& o) {
  if (auto st = check_example_options(example, o); !st.ok()) return st.error();
  auto prepared = std::make_unique<PreparedExample::Levels>();
  prepared->levels = o.levels, prepared->neighbourhood = o.neighbourhood, prepared->pca_dims = o.pca_dims;
  prepared->guide_weight = o.guide_weight, prepared->guided = !o.example_guide.empty();
  prepared->width = example.width, prepared->height = example.height;
  LevelInput finer;
  finer.colour = Plane{example.width, example.height, kColour, example.rgb};
  finer.mask = example.mask;
  if (prepared->guided) finer.guide = Plane{example.width, example.height, 1, o.example_guide};
  for (int l = 0; l < o.levels; ++l) {
    LevelInput coarser;
    if (l + 1 < o.levels) {
      coarser.colour = half_plane(finer.colour);
      coarser.mask = half_mask(finer.mask, finer.colour.width, finer.colour.height);
      if (prepared->guided) coarser.guide = half_plane(finer.guide);
    }
    std::string error;
    auto level = make_example_level(std::move(finer), o.neighbourhood, o.pca_dims, o.guide_weight, error);
    if (!level) return make_error(Errc::bad_input, "solid: " + error);
    prepared->finest_first.push_back(std::move(level));
    finer = std::move(coarser);
  }
  return std::shared_ptr<const PreparedExample>(new PreparedExample(std::move(prepared)));
}

Result<Volume> synthesize_solid(const Image& example, const SolidOptions& o, SolidReport* report) {
  const auto start = SteadyClock::now();
  auto prepared = prepare_example(example, o);
  if (!prepared.ok()) return prepared.error();
  auto solid = synthesize_solid(**prepared, o, report);
  if (report) report->seconds = seconds_since(start);
  return solid;
}

Result<Volume> synthesize_solid(const PreparedExample& example, const SolidOptions& o, SolidReport* report) {
  const PreparedExample::Levels& levels = example.levels();
  if (auto st = check_solid_options(levels, o); !st.ok()) return st.error();
  const auto start = SteadyClock::now();
  const std::vector<Grid> solid_guides = solid_guide_pyramid(o);
  SolidReport r;
  r.levels = o.levels;
  Grid s;
  Matches m;
  for (int l = o.levels - 1; l >= 0; --l) {
    const auto level_start = SteadyClock::now();
    const ExampleLevel& e = *levels.finest_first[size_t(l)];
    const Grid* guide = levels.guided ? &solid_guides[size_t(l)] : nullptr;
    const bool coarsest = l == o.levels - 1;
    Matches previous;
    if (coarsest) {
      s = initial_solid(e, {o.size[0] >> l, o.size[1] >> l, o.size[2] >> l}, guide, o.seed);
    } else {
      // The finer solid starts as the finer example's pixels at the inherited coordinates, not
      // as the coarse colours upsampled: those are blurred, and the search would then keep
      // matching the example's flattest parts.
      const Grid coarse = s;
      s = double_grid(coarse);
      previous = inherit(m, *levels.finest_first[size_t(l + 1)], coarse, e, s);
      optimise(e, s, previous, o);
      if (o.match_histograms) match_histograms(e, s);
    }
    const size_t step = size_t(o.levels - 1 - l);
    const int iterations = o.iterations[std::min(step, o.iterations.size() - 1)];
    for (int it = 0; it < iterations; ++it) {
      const bool first = it == 0;
      const SearchInput in{e, s, guide, coarsest && first ? nullptr : &previous, coarsest, o.search_eps};
      r.final_energy = search(in, m, r.searches);
      optimise(e, s, m, o);
      if (o.match_histograms) match_histograms(e, s);
      previous = m;
    }
    r.level_seconds.push_back(seconds_since(level_start));
  }
  Volume out;
  out.grid.dims = o.size;
  out.channels = 3;
  out.stored_type = VoxelType::rgb8;
  out.data = std::move(s.values);
  for (float& v : out.data) v = std::clamp(v, 0.0f, 1.0f);
  r.seconds = seconds_since(start);
  if (report) *report = std::move(r);
  return out;
}

}  // namespace limner
