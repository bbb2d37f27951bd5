// Cluster fitting (paper 3.2): Gaussians whose area is shared by the three channel histograms.
// A diagonal-covariance Gaussian mixture fitted by EM on the samples has exactly that property
// (one weight per cluster, a mean and sigma per channel). Start with one cluster; to add one,
// split one cluster along its widest channel and refit; stop when the fit error is under
// the threshold (and at least min_clusters are used). The cluster to split is the one whose split
// raises the likelihood most in a short trial fit. Deterministic: fixed chunking, ordered sums.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "limner/color_transfer.h"

namespace limner {
namespace {

constexpr int64_t kChunk = 4096;
constexpr int kMaxClustersHard = 32;

struct Mixture {
  int channels = 3;
  std::vector<double> weight;       // K
  std::vector<double> mean, sigma;  // K * channels
  int size() const { return static_cast<int>(weight.size()); }
};

// One EM run from `m`; returns the mean log-likelihood per sample. Components that lose all
// their samples are dropped.
double run_em(const std::vector<float>& x, int ch, Mixture& m, const std::array<double, 3>& min_sigma,
              int max_iterations) {
  const int64_t n = static_cast<int64_t>(x.size()) / ch;
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  double previous = -std::numeric_limits<double>::infinity();
  double log_likelihood = previous;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const int K = m.size();
    const int stride = K * (1 + 2 * ch) + 1;
    std::vector<double> constant(K), inv_sigma(static_cast<size_t>(K) * ch);
    for (int k = 0; k < K; ++k) {
      double c = std::log(std::max(m.weight[k], 1e-300));
      for (int j = 0; j < ch; ++j) {
        c -= std::log(m.sigma[k * ch + j]);
        inv_sigma[k * ch + j] = 1.0 / m.sigma[k * ch + j];
      }
      constant[k] = c;
    }
    std::vector<double> partial(static_cast<size_t>(chunks) * stride, 0.0);
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, chunks), [&](const tbb::blocked_range<int64_t>& range) {
      double log_p[kMaxClustersHard];
      for (int64_t c = range.begin(); c != range.end(); ++c) {
        double* acc = &partial[static_cast<size_t>(c) * stride];
        const int64_t end = std::min(n, (c + 1) * kChunk);
        for (int64_t i = c * kChunk; i < end; ++i) {
          const float* xi = &x[static_cast<size_t>(i) * ch];
          double best = -std::numeric_limits<double>::infinity();
          for (int k = 0; k < K; ++k) {
            double q = 0;
            for (int j = 0; j < ch; ++j) {
              const double z = (xi[j] - m.mean[k * ch + j]) * inv_sigma[k * ch + j];
              q += z * z;
            }
            log_p[k] = constant[k] - 0.5 * q;
            best = std::max(best, log_p[k]);
          }
          double total = 0;
          for (int k = 0; k < K; ++k) {
            log_p[k] = std::exp(log_p[k] - best);
            total += log_p[k];
          }
          acc[stride - 1] += best + std::log(total);
          const double inv_total = 1.0 / total;
          for (int k = 0; k < K; ++k) {
            const double r = log_p[k] * inv_total;
            double* a = acc + k * (1 + 2 * ch);
            a[0] += r;
            for (int j = 0; j < ch; ++j) {
              a[1 + j] += r * xi[j];
              a[1 + ch + j] += r * xi[j] * xi[j];
            }
          }
        }
      }
    });
    std::vector<double> sum(stride, 0.0);
    for (int64_t c = 0; c < chunks; ++c)
      for (int s = 0; s < stride; ++s) sum[s] += partial[static_cast<size_t>(c) * stride + s];
    log_likelihood = sum[stride - 1] / static_cast<double>(n);
    Mixture next;
    next.channels = ch;
    for (int k = 0; k < K; ++k) {
      const double* a = &sum[k * (1 + 2 * ch)];
      if (a[0] < 1e-9 * static_cast<double>(n) || a[0] <= 0) continue;
      next.weight.push_back(a[0] / static_cast<double>(n));
      for (int j = 0; j < ch; ++j) {
        const double mu = a[1 + j] / a[0];
        const double var = std::max(0.0, a[1 + ch + j] / a[0] - mu * mu);
        next.mean.push_back(mu);
        next.sigma.push_back(std::max(std::sqrt(var), min_sigma[j]));
      }
    }
    m = std::move(next);
    if (std::abs(log_likelihood - previous) < 1e-6 * std::max(1.0, std::abs(log_likelihood))) break;
    previous = log_likelihood;
  }
  return log_likelihood;
}

// Splits cluster k in two along its widest channel (relative to the channel range).
void split_cluster(Mixture& m, int k, const std::array<double, 3>& range) {
  const int ch = m.channels;
  int best_j = 0;
  for (int j = 1; j < ch; ++j)
    if (m.sigma[k * ch + j] / range[j] > m.sigma[k * ch + best_j] / range[best_j]) best_j = j;
  m.weight[k] *= 0.5;
  m.weight.push_back(m.weight[k]);
  for (int j = 0; j < ch; ++j) {
    double mu = m.mean[k * ch + j], sd = m.sigma[k * ch + j];
    if (j == best_j) {
      m.mean[k * ch + j] = mu - 0.6 * sd;
      m.sigma[k * ch + j] = 0.6 * sd;
      mu += 0.6 * sd;
      sd *= 0.6;
    }
    m.mean.push_back(mu);
    m.sigma.push_back(sd);
  }
}

// Adds one cluster: tries splitting each cluster, refits each candidate briefly on a small subset
// and keeps the candidate with the highest likelihood (a split that does not help, such as one
// of a narrow spike, gains nothing and loses to a split that does).
void split_best(Mixture& m, const std::vector<float>& probe, const std::array<double, 3>& range,
                const std::array<double, 3>& min_sigma) {
  constexpr int kProbeIterations = 8;
  Mixture best;
  double best_ll = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < m.size(); ++k) {
    Mixture candidate = m;
    split_cluster(candidate, k, range);
    const double ll = run_em(probe, m.channels, candidate, min_sigma, kProbeIterations);
    if (candidate.size() > m.size() && ll > best_ll + 1e-12) best_ll = ll, best = std::move(candidate);
  }
  if (best.size() > m.size())
    m = std::move(best);
  else
    split_cluster(m, 0, range);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z * 0.7071067811865476); }

// Largest difference between cumulative histogram and cumulative quantized mixture (tails folded
// into the end bins), over channels and bins.
double fit_error(const ColorFit& fit, const Mixture& m) {
  double worst = 0;
  for (int j = 0; j < fit.channels; ++j) {
    const auto& h = fit.histogram[j];
    const int bins = static_cast<int>(h.size());
    const double lo = fit.range_min[j], width = (fit.range_max[j] - fit.range_min[j]) / bins;
    double cumulative = 0;
    for (int b = 0; b + 1 < bins; ++b) {
      cumulative += h[b];
      const double edge = lo + width * (b + 1);
      double model = 0;
      for (int k = 0; k < m.size(); ++k)
        model += m.weight[k] * normal_cdf((edge - m.mean[k * m.channels + j]) / m.sigma[k * m.channels + j]);
      worst = std::max(worst, std::abs(cumulative - model));
    }
  }
  return worst;
}

}  // namespace

Result<ColorFit> fit_clusters(std::span<const float> samples, int channels, const FitOptions& options) {
  if (channels != 1 && channels != 3) return make_error(Errc::invalid_argument, "fit: channels must be 1 or 3");
  if (!(options.threshold > 0 && options.threshold < 1))
    return make_error(Errc::invalid_argument, "fit: threshold must lie in (0,1)");
  if (options.max_clusters < 1 || options.max_clusters > kMaxClustersHard || options.histogram_bins < 2)
    return make_error(Errc::invalid_argument, "fit: max_clusters must be 1..32 and histogram_bins >= 2");
  const int64_t n = static_cast<int64_t>(samples.size()) / channels;
  if (n < 1) return make_error(Errc::invalid_argument, "fit: no samples");

  ColorFit fit;
  fit.channels = channels;
  fit.sample_count = n;
  std::array<double, 3> range{1, 1, 1}, min_sigma{1, 1, 1};
  for (int j = 0; j < channels; ++j) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int64_t i = 0; i < n; ++i) {
      const float v = samples[static_cast<size_t>(i) * channels + j];
      if (!std::isfinite(v)) return make_error(Errc::bad_input, "fit: samples contain NaN or Inf");
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (hi - lo < 1e-6f) hi = lo + 1e-6f;  // a constant channel still gets a valid range
    fit.range_min[j] = lo, fit.range_max[j] = hi;
    range[j] = hi - lo;
    // A twentieth of a bin: far below what the fit error resolves, but EM cannot collapse onto a
    // single value (callers dither quantized data, see transfer.cpp).
    min_sigma[j] = 0.05 * range[j] / options.histogram_bins;
    auto& h = fit.histogram[j];
    h.assign(options.histogram_bins, 0.0f);
    std::vector<int64_t> counts(options.histogram_bins, 0);
    const double scale = options.histogram_bins / range[j];
    for (int64_t i = 0; i < n; ++i) {
      const int b = static_cast<int>((samples[static_cast<size_t>(i) * channels + j] - lo) * scale);
      ++counts[std::clamp(b, 0, options.histogram_bins - 1)];
    }
    for (int b = 0; b < options.histogram_bins; ++b) h[b] = static_cast<float>(static_cast<double>(counts[b]) / n);
  }
  for (int j = channels; j < 3; ++j) fit.range_min[j] = fit.range_min[0], fit.range_max[j] = fit.range_max[0];

  // EM on a deterministic evenly strided subset when there are many samples.
  const int64_t m_count = std::min<int64_t>(n, std::max(1000, options.max_fit_samples));
  std::vector<float> subset(static_cast<size_t>(m_count) * channels);
  for (int64_t i = 0; i < m_count; ++i) {
    const int64_t src = static_cast<int64_t>((static_cast<double>(i) + 0.5) * static_cast<double>(n) / m_count);
    for (int j = 0; j < channels; ++j)
      subset[static_cast<size_t>(i) * channels + j] = samples[static_cast<size_t>(src) * channels + j];
  }

  // A smaller evenly strided probe set for choosing which cluster to split.
  constexpr int64_t kProbeSamples = 20000;
  const int64_t probe_count = std::min<int64_t>(m_count, kProbeSamples);
  std::vector<float> probe(static_cast<size_t>(probe_count) * channels);
  for (int64_t i = 0; i < probe_count; ++i) {
    const int64_t src =
        static_cast<int64_t>((static_cast<double>(i) + 0.5) * static_cast<double>(m_count) / probe_count);
    for (int j = 0; j < channels; ++j)
      probe[static_cast<size_t>(i) * channels + j] = subset[static_cast<size_t>(src) * channels + j];
  }

  Mixture mixture;
  mixture.channels = channels;
  mixture.weight = {1.0};
  for (int j = 0; j < channels; ++j) {
    mixture.mean.push_back(0.5 * (fit.range_min[j] + fit.range_max[j]));
    mixture.sigma.push_back(range[j] / 4);
  }
  const int min_clusters = std::clamp(options.min_clusters, 1, options.max_clusters);
  double error = 1;
  // Bounded: a split whose half loses all its samples is dropped again and retried.
  for (int attempt = 0; attempt < 4 * options.max_clusters + 4; ++attempt) {
    run_em(subset, channels, mixture, min_sigma, options.max_em_iterations);
    error = fit_error(fit, mixture);
    const int K = mixture.size();
    const int counted = static_cast<int>(std::count_if(mixture.weight.begin(), mixture.weight.end(),
                                                       [&](double w) { return w >= options.min_counted_area; }));
    if ((counted >= min_clusters && error < options.threshold) || K >= options.max_clusters) break;
    if (K >= static_cast<int>(m_count)) break;
    split_best(mixture, probe, range, min_sigma);
  }
  fit.fit_error = static_cast<float>(error);
  fit.reached_threshold = error < options.threshold;

  for (int k = 0; k < mixture.size(); ++k) {
    ColorCluster c;
    c.area = static_cast<float>(mixture.weight[k]);
    for (int j = 0; j < 3; ++j) {
      const int src = j < channels ? j : 0;  // luminance-only fits repeat the channel: [c, c, c]
      c.mean[j] = static_cast<float>(mixture.mean[k * channels + src]);
      c.sigma[j] = static_cast<float>(mixture.sigma[k * channels + src]);
    }
    fit.clusters.push_back(c);
  }
  std::stable_sort(fit.clusters.begin(), fit.clusters.end(),
                   [](const ColorCluster& a, const ColorCluster& b) { return a.mean[0] < b.mean[0]; });
  return fit;
}

}  // namespace limner
