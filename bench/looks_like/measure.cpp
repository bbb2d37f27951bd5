// The looks-like measure, mirroring ../shared/tools/looks_like with the same constants: cielab(),
// _patches(), _down(), _bidirectional(), looks_like(), palette_fit() and object_region(). Only the
// random draws differ (std::mt19937_64 here, numpy's generator there), so the two agree to the
// sampling noise of 3000 patches, not digit for digit.
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <random>

#include "looks_like.h"

namespace looks_like {
namespace {

constexpr int kDim = 3 * kPatch * kPatch;  // floats per patch, channel-major as the Python's
constexpr double kScales[4] = {0.25, 0.5, 1.0, 2.0};

// sRGB in [0,1] to CIE L*a*b* (D65), divided by 100 (cielab() of the Python).
void cielab(double r, double g, double b, float out[3]) {
  auto lin = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  r = lin(r), g = lin(g), b = lin(b);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = (0.2126 * r + 0.7152 * g + 0.0722 * b) / 1.0;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  constexpr double e = (6.0 / 29) * (6.0 / 29) * (6.0 / 29);
  auto f = [](double t) { return t > e ? std::cbrt(t) : t / (3 * (6.0 / 29) * (6.0 / 29)) + 4.0 / 29; };
  const double fx = f(x), fy = f(y), fz = f(z);
  out[0] = float((116 * fy - 16) / 100.0);
  out[1] = float(500 * (fx - fy) / 100.0);
  out[2] = float(200 * (fy - fz) / 100.0);
}

// A region in CIELab / 100 with the top-left corners of the patches that lie wholly inside it.
struct LabRegion {
  int w = 0, h = 0;
  std::vector<float> lab;           // w * h * 3 (only pixels inside the mask are computed)
  std::vector<uint32_t> positions;  // y * w + x
};

LabRegion to_lab(const Region& r) {
  LabRegion out;
  out.w = r.w, out.h = r.h;
  out.lab.assign(size_t(r.w) * size_t(r.h) * 3, 0.0f);
  tbb::parallel_for(0, r.h, [&](int y) {
    for (int x = 0; x < r.w; ++x) {
      const size_t i = size_t(y) * size_t(r.w) + size_t(x);
      if (r.mask[i]) cielab(r.rgb[i * 3], r.rgb[i * 3 + 1], r.rgb[i * 3 + 2], &out.lab[i * 3]);
    }
  });
  // Summed-area table of the mask: a patch is inside when its k x k sum is k * k.
  const int W = r.w + 1;
  std::vector<uint32_t> sat(size_t(W) * size_t(r.h + 1), 0);
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x)
      sat[size_t(y + 1) * W + size_t(x + 1)] = (r.mask[size_t(y) * r.w + size_t(x)] ? 1u : 0u) +
                                               sat[size_t(y) * W + size_t(x + 1)] + sat[size_t(y + 1) * W + size_t(x)] -
                                               sat[size_t(y) * W + size_t(x)];
  for (int y = 0; y + kPatch <= r.h; ++y)
    for (int x = 0; x + kPatch <= r.w; ++x) {
      const uint32_t s = sat[size_t(y + kPatch) * W + size_t(x + kPatch)] - sat[size_t(y) * W + size_t(x + kPatch)] -
                         sat[size_t(y + kPatch) * W + size_t(x)] + sat[size_t(y) * W + size_t(x)];
      if (s == uint32_t(kPatch * kPatch)) out.positions.push_back(uint32_t(y * r.w + x));
    }
  return out;
}

// _down(): reduced f times, box-filtered pixels, and blocks wholly inside the mask.
Region down(const Region& r, int f) {
  if (f == 1) return r;
  Region out;
  out.w = r.w / f, out.h = r.h / f;
  out.rgb.assign(size_t(out.w) * size_t(out.h) * 3, 0.0f);
  out.mask.assign(size_t(out.w) * size_t(out.h), 0);
  for (int y = 0; y < out.h; ++y)
    for (int x = 0; x < out.w; ++x) {
      double sum[3] = {0, 0, 0};
      bool all = true;
      for (int dy = 0; dy < f; ++dy)
        for (int dx = 0; dx < f; ++dx) {
          const size_t i = size_t(y * f + dy) * size_t(r.w) + size_t(x * f + dx);
          for (int c = 0; c < 3; ++c) sum[c] += r.rgb[i * 3 + size_t(c)];
          all = all && r.mask[i];
        }
      const size_t o = size_t(y) * size_t(out.w) + size_t(x);
      for (int c = 0; c < 3; ++c) out.rgb[o * 3 + size_t(c)] = float(sum[c] / (f * f));
      out.mask[o] = all ? 1 : 0;
    }
  return out;
}

// k distinct indices of 0..n-1, uniformly (rng.choice(n, k, replace=False)).
std::vector<uint32_t> choose(size_t n, size_t k, std::mt19937_64& rng) {
  std::vector<uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  k = std::min(k, n);
  for (size_t i = 0; i < k; ++i) {
    std::uniform_int_distribution<size_t> pick(i, n - 1);
    std::swap(idx[i], idx[pick(rng)]);
  }
  idx.resize(k);
  return idx;
}

// _patches(): at most n patches of a region at random, appended to `out` (kDim floats each).
void draw_patches(const LabRegion& r, size_t n, std::mt19937_64& rng, std::vector<float>& out) {
  for (uint32_t p : choose(r.positions.size(), n, rng)) {
    const int x0 = int(r.positions[p] % uint32_t(r.w)), y0 = int(r.positions[p] / uint32_t(r.w));
    for (int c = 0; c < 3; ++c)
      for (int dy = 0; dy < kPatch; ++dy)
        for (int dx = 0; dx < kPatch; ++dx)
          out.push_back(r.lab[(size_t(y0 + dy) * size_t(r.w) + size_t(x0 + dx)) * 3 + size_t(c)]);
  }
}

// _bidirectional() (Simakov et al. 2008): half the mean over a's patches of the distance to the
// nearest patch of b plus half the same from b to a. One pass over the distance matrix gives
// both: its row minima and its column minima. B is laid out dimension-major so that the inner
// loop runs over 256 patches of b at once (vectorised without reassociating a sum).
double bidirectional(const std::vector<float>& a, const std::vector<float>& b) {
  const size_t na = a.size() / kDim, nb = b.size() / kDim;
  if (na == 0 || nb == 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<float> bt(size_t(kDim) * nb);
  for (size_t j = 0; j < nb; ++j)
    for (int d = 0; d < kDim; ++d) bt[size_t(d) * nb + j] = b[j * kDim + size_t(d)];
  std::vector<float> row_min(na);
  tbb::combinable<std::vector<float>> col_min(
      [nb] { return std::vector<float>(nb, std::numeric_limits<float>::max()); });
  constexpr size_t kBlock = 256;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, na, 8), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<float>& cols = col_min.local();
    float acc[kBlock];
    for (size_t i = range.begin(); i < range.end(); ++i) {
      const float* ai = &a[i * kDim];
      float best = std::numeric_limits<float>::max();
      for (size_t j0 = 0; j0 < nb; j0 += kBlock) {
        const size_t len = std::min(kBlock, nb - j0);
        std::fill(acc, acc + len, 0.0f);
        for (int d = 0; d < kDim; ++d) {
          const float ad = ai[d];
          const float* row = &bt[size_t(d) * nb + j0];
          for (size_t j = 0; j < len; ++j) {
            const float t = ad - row[j];
            acc[j] += t * t;
          }
        }
        for (size_t j = 0; j < len; ++j) {
          best = std::min(best, acc[j]);
          cols[j0 + j] = std::min(cols[j0 + j], acc[j]);
        }
      }
      row_min[i] = best;
    }
  });
  std::vector<float> cols(nb, std::numeric_limits<float>::max());
  col_min.combine_each([&](const std::vector<float>& c) {
    for (size_t j = 0; j < nb; ++j) cols[j] = std::min(cols[j], c[j]);
  });
  double sa = 0, sb = 0;
  for (float v : row_min) sa += std::sqrt(double(std::max(v, 0.0f)));
  for (float v : cols) sb += std::sqrt(double(std::max(v, 0.0f)));
  return 0.5 * (sa / double(na) + sb / double(nb));
}

Region full_region(const Image8& e) {
  Region r;
  r.w = e.w, r.h = e.h;
  r.rgb.resize(e.rgb.size());
  for (size_t i = 0; i < e.rgb.size(); ++i) r.rgb[i] = float(e.rgb[i] / 255.0);
  r.mask.assign(size_t(e.w) * size_t(e.h), 1);
  return r;
}

// ---- PIL's resampling (libImaging/Resample.c): separable, 8-bit fixed point per pass ----

constexpr int kPrecisionBits = 32 - 8 - 2;

struct Coefficients {
  int ksize = 0;
  std::vector<int> bounds;  // per output pixel: first input pixel, count
  std::vector<int32_t> k;   // per output pixel: ksize fixed-point weights
};

Coefficients coefficients(int in_size, int out_size, bool box) {
  Coefficients c;
  const double scale = double(in_size) / out_size;
  const double filterscale = std::max(scale, 1.0);
  const double support = (box ? 0.5 : 1.0) * filterscale;
  c.ksize = int(std::ceil(support)) * 2 + 1;
  c.bounds.resize(size_t(out_size) * 2);
  c.k.assign(size_t(out_size) * size_t(c.ksize), 0);
  auto filter = [box](double x) {
    if (box) return (x > -0.5 && x <= 0.5) ? 1.0 : 0.0;
    x = std::fabs(x);
    return x < 1.0 ? 1.0 - x : 0.0;
  };
  std::vector<double> w(size_t(c.ksize));
  for (int xx = 0; xx < out_size; ++xx) {
    const double center = (xx + 0.5) * scale, ss = 1.0 / filterscale;
    const int xmin = std::max(int(center - support + 0.5), 0);
    const int xmax = std::min(int(center + support + 0.5), in_size) - xmin;
    double ww = 0;
    for (int x = 0; x < xmax; ++x) ww += (w[size_t(x)] = filter((x + xmin - center + 0.5) * ss));
    for (int x = 0; x < xmax; ++x) {
      const double v = ww != 0.0 ? w[size_t(x)] / ww : w[size_t(x)];
      c.k[size_t(xx) * size_t(c.ksize) + size_t(x)] =
          int32_t(v < 0 ? -0.5 + v * (1 << kPrecisionBits) : 0.5 + v * (1 << kPrecisionBits));
    }
    c.bounds[size_t(xx) * 2] = xmin;
    c.bounds[size_t(xx) * 2 + 1] = xmax;
  }
  return c;
}

uint8_t clip8(int32_t v) { return uint8_t(std::clamp(v >> kPrecisionBits, 0, 255)); }

}  // namespace

Image8 pil_resize(const Image8& in, int w, int h, bool box) {
  Image8 cur = in;
  if (w != in.w) {  // horizontal pass
    const Coefficients c = coefficients(in.w, w, box);
    Image8 out{w, cur.h, std::vector<uint8_t>(size_t(w) * size_t(cur.h) * 3)};
    for (int y = 0; y < cur.h; ++y)
      for (int xx = 0; xx < w; ++xx) {
        const int xmin = c.bounds[size_t(xx) * 2], xmax = c.bounds[size_t(xx) * 2 + 1];
        const int32_t* k = &c.k[size_t(xx) * size_t(c.ksize)];
        for (int ch = 0; ch < 3; ++ch) {
          int32_t ss = 1 << (kPrecisionBits - 1);
          for (int x = 0; x < xmax; ++x)
            ss += cur.rgb[(size_t(y) * size_t(cur.w) + size_t(x + xmin)) * 3 + size_t(ch)] * k[x];
          out.rgb[(size_t(y) * size_t(w) + size_t(xx)) * 3 + size_t(ch)] = clip8(ss);
        }
      }
    cur = std::move(out);
  }
  if (h != in.h) {  // vertical pass
    const Coefficients c = coefficients(in.h, h, box);
    Image8 out{cur.w, h, std::vector<uint8_t>(size_t(cur.w) * size_t(h) * 3)};
    for (int yy = 0; yy < h; ++yy) {
      const int ymin = c.bounds[size_t(yy) * 2], ymax = c.bounds[size_t(yy) * 2 + 1];
      const int32_t* k = &c.k[size_t(yy) * size_t(c.ksize)];
      for (int x = 0; x < cur.w; ++x)
        for (int ch = 0; ch < 3; ++ch) {
          int32_t ss = 1 << (kPrecisionBits - 1);
          for (int y = 0; y < ymax; ++y)
            ss += cur.rgb[(size_t(y + ymin) * size_t(cur.w) + size_t(x)) * 3 + size_t(ch)] * k[y];
          out.rgb[(size_t(yy) * size_t(cur.w) + size_t(x)) * 3 + size_t(ch)] = clip8(ss);
        }
    }
    cur = std::move(out);
  }
  return cur;
}

Figure measure(const Image8& example, const std::vector<Region>& regions, uint64_t seed) {
  std::mt19937_64 rng(seed);
  // The reduced regions in Lab, per octave (they do not depend on the example's scale).
  std::array<std::vector<LabRegion>, 3> octaves;
  for (int j = 0; j < 3; ++j)
    for (const Region& r : regions) octaves[size_t(j)].push_back(to_lab(down(r, 1 << j)));
  Figure best;
  for (double s : kScales) {
    std::vector<double> scores, ds;
    for (int j = 0; j < 3; ++j) {
      const int f = 1 << j;
      std::vector<float> reg;
      for (const LabRegion& r : octaves[size_t(j)]) draw_patches(r, kMaxPatches, rng, reg);
      const int w = int(example.w * s / f), h = int(example.h * s / f);
      const size_t n_reg = reg.size() / kDim;
      if (n_reg < size_t(kMinObjectPatches) || std::min(w, h) < 6 * kPatch) break;
      if (n_reg > size_t(kMaxPatches)) {  // reg[rng.choice(len(reg), n, replace=False)]
        std::vector<float> sub;
        sub.reserve(size_t(kMaxPatches) * kDim);
        for (uint32_t i : choose(n_reg, kMaxPatches, rng))
          sub.insert(sub.end(), reg.begin() + long(i) * kDim, reg.begin() + long(i + 1) * kDim);
        reg = std::move(sub);
      }
      const LabRegion e = to_lab(full_region(pil_resize(example, w, h, s / f < 1)));
      std::vector<float> ep;
      draw_patches(e, kMaxPatches, rng, ep);
      double mean[3] = {0, 0, 0};  // mean Lab of the resized example: the flat patch
      for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
        for (int c = 0; c < 3; ++c) mean[c] += e.lab[i * 3 + size_t(c)];
      std::vector<float> flat(kDim);
      for (int c = 0; c < 3; ++c)
        std::fill(flat.begin() + c * kPatch * kPatch, flat.begin() + (c + 1) * kPatch * kPatch,
                  float(mean[c] / (double(w) * h)));
      const double d_flat = bidirectional(flat, ep), d = bidirectional(reg, ep);
      scores.push_back(d / d_flat);
      ds.push_back(d);
    }
    if (scores.size() < 3) continue;
    const double score = (scores[0] + scores[1] + scores[2]) / 3;
    if (!best.measured || score < best.looks_like) {
      best.measured = true;
      best.looks_like = score;
      best.scale = s;
      for (int j = 0; j < 3; ++j) best.per_octave[size_t(j)] = scores[size_t(j)], best.d[size_t(j)] = ds[size_t(j)];
    }
  }
  return best;
}

PaletteFit palette_fit(const Image8& example, const std::vector<Region>& regions, uint64_t seed) {
  std::mt19937_64 rng(seed);
  // The example's colours, rounded to whole CIELab units (np.round: halves to even), once each.
  std::vector<std::array<float, 3>> ex;
  for (size_t i = 0; i < example.rgb.size() / 3; ++i) {
    float lab[3];
    cielab(example.rgb[i * 3] / 255.0, example.rgb[i * 3 + 1] / 255.0, example.rgb[i * 3 + 2] / 255.0, lab);
    ex.push_back({std::nearbyint(lab[0] * 100.0f), std::nearbyint(lab[1] * 100.0f), std::nearbyint(lab[2] * 100.0f)});
  }
  std::sort(ex.begin(), ex.end());
  ex.erase(std::unique(ex.begin(), ex.end()), ex.end());
  std::vector<std::array<float, 3>> px;  // every object pixel of every plane
  for (const Region& r : regions)
    for (size_t i = 0; i < r.mask.size(); ++i)
      if (r.mask[i]) px.push_back({r.rgb[i * 3], r.rgb[i * 3 + 1], r.rgb[i * 3 + 2]});
  PaletteFit out;
  if (px.empty() || ex.empty()) return out;
  const std::vector<uint32_t> pick = choose(px.size(), kPalettePixels, rng);
  std::vector<uint8_t> near(pick.size(), 0);
  tbb::parallel_for(size_t(0), pick.size(), [&](size_t i) {
    float lab[3];
    const auto& p = px[pick[i]];
    cielab(p[0], p[1], p[2], lab);
    const double l[3] = {lab[0] * 100.0, lab[1] * 100.0, lab[2] * 100.0};
    double best = std::numeric_limits<double>::max();
    for (const auto& e : ex)
      best =
          std::min(best, (l[0] - e[0]) * (l[0] - e[0]) + (l[1] - e[1]) * (l[1] - e[1]) + (l[2] - e[2]) * (l[2] - e[2]));
    near[i] = std::sqrt(best) <= kPaletteDeltaE ? 1 : 0;
  });
  out.pixels = int(pick.size());
  out.fit = double(std::count(near.begin(), near.end(), uint8_t(1))) / double(pick.size());
  return out;
}

// ---- object_region(): scipy.ndimage with its default 4-connected cross, border_value 0 ----
namespace {

using Mask = std::vector<uint8_t>;

Mask step(const Mask& m, int w, int h, bool erode) {
  Mask out(m.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      const bool n[4] = {x > 0 && m[i - 1], x + 1 < w && m[i + 1], y > 0 && m[i - size_t(w)],
                         y + 1 < h && m[i + size_t(w)]};
      out[i] = erode ? (m[i] && n[0] && n[1] && n[2] && n[3]) : (m[i] || n[0] || n[1] || n[2] || n[3]);
    }
  return out;
}

Mask repeat(Mask m, int w, int h, bool erode, int times) {
  for (int t = 0; t < times; ++t) m = step(m, w, h, erode);
  return m;
}

// binary_fill_holes: everything but the background 4-connected to the image border.
Mask fill_holes(const Mask& m, int w, int h) {
  Mask outside(m.size(), 0);
  std::deque<size_t> todo;
  auto seed = [&](size_t i) {
    if (!m[i] && !outside[i]) outside[i] = 1, todo.push_back(i);
  };
  for (int x = 0; x < w; ++x) seed(size_t(x)), seed(size_t(h - 1) * size_t(w) + size_t(x));
  for (int y = 0; y < h; ++y) seed(size_t(y) * size_t(w)), seed(size_t(y) * size_t(w) + size_t(w - 1));
  while (!todo.empty()) {
    const size_t i = todo.front();
    todo.pop_front();
    const int x = int(i % size_t(w)), y = int(i / size_t(w));
    if (x > 0) seed(i - 1);
    if (x + 1 < w) seed(i + 1);
    if (y > 0) seed(i - size_t(w));
    if (y + 1 < h) seed(i + size_t(w));
  }
  Mask out(m.size());
  for (size_t i = 0; i < m.size(); ++i) out[i] = outside[i] ? 0 : 1;
  return out;
}

}  // namespace

std::vector<uint8_t> diff_region(const std::vector<uint8_t>& on_rgba, const std::vector<uint8_t>& off_rgba, int w,
                                 int h) {
  Mask m(size_t(w) * size_t(h));
  for (size_t i = 0; i < m.size(); ++i) {
    double sum = 0;
    for (size_t c = 0; c < 3; ++c) sum += std::fabs(on_rgba[i * 4 + c] / 255.0 - off_rgba[i * 4 + c] / 255.0);
    m[i] = sum > 0.02 ? 1 : 0;
  }
  m = repeat(repeat(m, w, h, false, 4), w, h, true, 4);  // binary_closing(iterations=4)
  m = fill_holes(m, w, h);
  return repeat(repeat(m, w, h, true, 2), w, h, false, 2);  // binary_opening(iterations=2)
}

}  // namespace looks_like
