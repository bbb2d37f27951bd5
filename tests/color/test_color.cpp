// Colour transfer: l-alpha-beta conversion, cluster fit, mapping, transfer, distance.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "limner/color_transfer.h"

namespace limner {
namespace {

// Expected values computed separately (Python, double precision) from the published matrices:
// LMS = [0.3811 0.5783 0.0402; 0.1967 0.7244 0.0782; 0.0241 0.1288 0.8444] RGB,
// log10(LMS + 1/255), l = (L+M+S)/sqrt3, alpha = (L+M-2S)/sqrt6, beta = (L-M)/sqrt2.
TEST(Lab, MatchesPublishedMatricesNotCielab) {
  struct Case {
    std::array<float, 3> rgb;
    Lab lab;
  };
  const Case cases[] = {
      {{1, 1, 1}, {0.0019940f, 0.0007606f, 0.0000918f}},
      {{1, 0, 0}, {-1.5384334f, 0.8135890f, 0.2001872f}},
      {{0.2f, 0.5f, 0.8f}, {-0.4917959f, -0.1937841f, -0.0471164f}},
      {{0, 0, 0}, {-4.1682499f, 0.0f, 0.0f}},
  };
  for (const auto& c : cases) {
    const Lab lab = rgb_to_lab(c.rgb);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(lab[j], c.lab[j], 2e-5f) << "rgb " << c.rgb[0] << "," << c.rgb[1] << "," << c.rgb[2];
  }
  // CIELab would give L* = 100 for white; this space gives l close to 0.
  EXPECT_LT(std::abs(rgb_to_lab({1, 1, 1})[0]), 0.01f);
}

TEST(Lab, InverseMatchesPublishedMatrix) {
  // Reinhard et al. 2001 print an inverse that is not quite the inverse of their forward matrix:
  // exactly it is [4.4687 -3.5887 0.1196; -1.2197 2.3831 -0.1626; 0.0585 -0.2611 1.2057]
  // (computed with exact fractions). The bottom row differs by up to 0.018, the rest by < 3e-3.
  const float published[3][3] = {
      {4.4679f, -3.5873f, 0.1193f}, {-1.2186f, 2.3809f, -0.1624f}, {0.0497f, -0.2439f, 1.2045f}};
  const auto inverse = lms_to_rgb_matrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(inverse[r][c], published[r][c], r == 2 ? 0.02f : 3e-3f) << r << "," << c;
  const float exact[3][3] = {{4.4687f, -3.5887f, 0.1196f}, {-1.2197f, 2.3831f, -0.1626f}, {0.0585f, -0.2611f, 1.2057f}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(inverse[r][c], exact[r][c], 1e-4f) << r << "," << c;
}

TEST(Lab, RoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const std::array<float, 3> rgb{u(rng), u(rng), u(rng)};
    const auto back = lab_to_rgb(rgb_to_lab(rgb));
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(back[j], rgb[j], 1e-4f);
  }
}

std::vector<float> mixture_samples(const std::vector<ColorCluster>& truth, int n, int channels, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<float> out;
  for (const auto& c : truth) {
    std::normal_distribution<float> g(0, 1);
    const int count = static_cast<int>(std::lround(c.area * n));
    for (int i = 0; i < count; ++i)
      for (int j = 0; j < channels; ++j) out.push_back(c.mean[j] + c.sigma[j] * g(rng));
  }
  return out;
}

TEST(Fit, FindsKnownColourMixture) {
  const std::vector<ColorCluster> truth = {
      {{-1.0f, 0.05f, 0.00f}, {0.05f, 0.02f, 0.02f}, 0.5f},
      {{-0.6f, -0.10f, 0.05f}, {0.04f, 0.02f, 0.01f}, 0.3f},
      {{-0.3f, 0.10f, -0.05f}, {0.03f, 0.03f, 0.02f}, 0.2f},
  };
  const auto samples = mixture_samples(truth, 60000, 3, 1);
  FitOptions options;
  auto fit = fit_clusters(samples, 3, options);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  ASSERT_EQ(fit->clusters.size(), 3u);
  EXPECT_LT(fit->fit_error, options.threshold);
  for (size_t k = 0; k < 3; ++k) {  // clusters come sorted by l, as the truth is
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(fit->clusters[k].mean[j], truth[k].mean[j], 0.01f);
      EXPECT_NEAR(fit->clusters[k].sigma[j], truth[k].sigma[j], 0.01f);
    }
    EXPECT_NEAR(fit->clusters[k].area, truth[k].area, 0.02f);
  }
}

TEST(Fit, OverlappingChannelNeedsSharedAreas) {
  // Two clusters with the same l but different alpha: l alone shows one peak.
  const std::vector<ColorCluster> truth = {{{-1.0f, -0.2f, 0.0f}, {0.05f, 0.03f, 0.02f}, 0.6f},
                                           {{-1.0f, 0.2f, 0.0f}, {0.05f, 0.03f, 0.02f}, 0.4f}};
  auto fit = fit_clusters(mixture_samples(truth, 40000, 3, 2), 3, FitOptions{});
  ASSERT_TRUE(fit.ok());
  ASSERT_EQ(fit->clusters.size(), 2u);
  std::vector<float> alphas{fit->clusters[0].mean[1], fit->clusters[1].mean[1]};
  std::sort(alphas.begin(), alphas.end());
  EXPECT_NEAR(alphas[0], -0.2f, 0.01f);
  EXPECT_NEAR(alphas[1], 0.2f, 0.01f);
}

TEST(Fit, LuminanceOnlyAndMinClusters) {
  const std::vector<ColorCluster> truth = {{{-2.0f}, {0.1f}, 0.7f}, {{-0.5f}, {0.1f}, 0.3f}};
  const auto samples = mixture_samples(truth, 30000, 1, 3);
  auto fit = fit_clusters(samples, 1, FitOptions{});
  ASSERT_TRUE(fit.ok());
  ASSERT_EQ(fit->clusters.size(), 2u);
  EXPECT_NEAR(fit->clusters[0].mean[0], -2.0f, 0.01f);
  EXPECT_NEAR(fit->clusters[1].mean[0], -0.5f, 0.01f);
  EXPECT_EQ(fit->clusters[0].mean[1], fit->clusters[0].mean[0]);  // [c, c, c]
  FitOptions at_least_four;
  at_least_four.min_clusters = 4;
  auto more = fit_clusters(samples, 1, at_least_four);
  ASSERT_TRUE(more.ok());
  EXPECT_GE(more->clusters.size(), 4u);
  const float area = std::accumulate(more->clusters.begin(), more->clusters.end(), 0.0f,
                                     [](float s, const ColorCluster& c) { return s + c.area; });
  EXPECT_NEAR(area, 1.0f, 1e-4f);
}

TEST(Mapping, OneToOneKnownOptimum) {
  const std::vector<float> s{0.5f, 0.3f, 0.2f}, e{0.2f, 0.5f, 0.3f};
  auto m = map_clusters(s, e);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->search, "exhaustive");
  EXPECT_EQ(m->source_to_example, (std::vector<int>{1, 2, 0}));
  EXPECT_NEAR(m->error, 0.0, 1e-12);
}

TEST(Mapping, SortedMatchingEqualsExhaustive) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 7;
    std::vector<float> s(n), e(n);
    for (auto* v : {&s, &e}) {
      for (auto& x : *v) x = std::uniform_real_distribution<float>(0.01f, 1)(rng);
      const float total = std::accumulate(v->begin(), v->end(), 0.0f);
      for (auto& x : *v) x /= total;
    }
    auto m = map_clusters(s, e);
    ASSERT_TRUE(m.ok());
    // Sorted matching error, computed here directly.
    std::vector<double> ss(s.begin(), s.end()), es(e.begin(), e.end());
    std::sort(ss.begin(), ss.end()), std::sort(es.begin(), es.end());
    double sorted_error = 0;
    for (int i = 0; i < n; ++i) sorted_error += (ss[i] - es[i]) * (ss[i] - es[i]);
    EXPECT_NEAR(m->error, sorted_error, 1e-9);
  }
  std::vector<float> ten(10, 0.1f);
  auto big = map_clusters(ten, ten);
  ASSERT_TRUE(big.ok());
  EXPECT_EQ(big->search, "greedy-sorted");
}

TEST(Mapping, MergesToKnownOptimum) {
  // {0.3,0.2} + {0.25,0.25} matches {0.5,0.5} exactly; no other merge does.
  const std::vector<float> s{0.3f, 0.25f, 0.2f, 0.25f}, e{0.5f, 0.5f};
  auto m = map_clusters(s, e);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->search, "partitions");
  EXPECT_NEAR(m->error, 0.0, 1e-12);
  EXPECT_EQ(m->source_to_example[0], m->source_to_example[2]);
  EXPECT_EQ(m->source_to_example[1], m->source_to_example[3]);
  EXPECT_NE(m->source_to_example[0], m->source_to_example[1]);

  // Small details merge into the small example cluster: {0.1,0.1} -> 0.2, 0.8 -> 0.8.
  const std::vector<float> s2{0.1f, 0.8f, 0.1f}, e2{0.8f, 0.2f};
  auto m2 = map_clusters(s2, e2);
  ASSERT_TRUE(m2.ok());
  EXPECT_EQ(m2->source_to_example, (std::vector<int>{1, 0, 1}));
  EXPECT_NEAR(m2->error, 0.0, 1e-12);
  ASSERT_EQ(m2->groups.size(), 2u);
  EXPECT_EQ(m2->groups[1], (std::vector<int>{0, 2}));

  EXPECT_FALSE(map_clusters(e2, s2).ok());  // fewer source than example clusters
}

// Two well separated colour regions in the source, two in the example with the same areas:
// after transfer the voxels nearest each source cluster carry the mapped example cluster's
// mean and sigma.
struct Scene {
  Volume source;
  Image example;
};

Scene make_scene(bool scalar) {
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0, 1);
  Scene s;
  s.source.grid.dims = {40, 40, 20};
  s.source.channels = scalar ? 1 : 3;
  const int64_t n = s.source.grid.voxel_count();
  for (int64_t i = 0; i < n; ++i) {
    const bool big = (i % 10) < 7;  // 70% / 30%
    if (scalar) {
      s.source.data.push_back(big ? 300.0f + 10.0f * g(rng) : 900.0f + 20.0f * g(rng));
    } else {
      const Lab lab = big ? Lab{-1.2f + 0.04f * g(rng), 0.02f * g(rng), 0.02f * g(rng)}
                          : Lab{-0.4f + 0.04f * g(rng), 0.15f + 0.02f * g(rng), 0.01f * g(rng)};
      const auto rgb = lab_to_rgb(lab);
      for (float v : rgb) s.source.data.push_back(v);
    }
  }
  s.example.width = 200, s.example.height = 100;
  for (int p = 0; p < 20000; ++p) {
    const bool big = (p % 10) < 7;
    const Lab lab = big ? Lab{-0.5f + 0.05f * g(rng), -0.1f + 0.02f * g(rng), 0.08f + 0.02f * g(rng)}
                        : Lab{-1.5f + 0.03f * g(rng), 0.2f + 0.03f * g(rng), -0.05f + 0.02f * g(rng)};
    const auto rgb = lab_to_rgb(lab);
    for (float v : rgb) s.example.rgb.push_back(std::clamp(v, 0.0f, 1.0f));
  }
  return s;
}

void expect_cluster_statistics_transferred(bool scalar) {
  const Scene scene = make_scene(scalar);
  TransferOptions options;
  TransferReport report;
  auto out = transfer_colors(scene.source, {}, scene.example, options, &report);
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_EQ(report.example.clusters.size(), 2u);
  ASSERT_EQ(report.source.clusters.size(), 2u);
  // Big (70%) source cluster -> big example cluster.
  const int64_t n = scene.source.grid.voxel_count();
  for (int big = 0; big < 2; ++big) {
    const ColorCluster& want = report.example.clusters[report.mapping.source_to_example[big ? 0 : 1]];
    // In these scenes the big source cluster is the darker one (sorted first).
    std::array<double, 3> sum{}, sum2{};
    int64_t count = 0;
    for (int64_t i = 0; i < n; ++i) {
      if (((i % 10) < 7) != static_cast<bool>(big)) continue;
      const float* c = &out->data[i * 3];
      const Lab lab = rgb_to_lab({c[0], c[1], c[2]});
      for (int j = 0; j < 3; ++j) sum[j] += lab[j], sum2[j] += lab[j] * lab[j];
      ++count;
    }
    for (int j = 0; j < 3; ++j) {
      const double mean = sum[j] / count, sigma = std::sqrt(sum2[j] / count - mean * mean);
      EXPECT_NEAR(mean, want.mean[j], 0.02) << "cluster " << big << " channel " << j;
      EXPECT_NEAR(sigma, want.sigma[j], 0.25 * want.sigma[j] + 0.005) << "cluster " << big << " channel " << j;
    }
  }
  // The 70% area maps to the 70% area.
  EXPECT_NEAR(report.example.clusters[report.mapping.source_to_example[0]].area, 0.7f, 0.03f);
}

TEST(Transfer, ColourSourceClustersGetExampleStatistics) { expect_cluster_statistics_transferred(false); }
TEST(Transfer, ScalarSourceClustersGetExampleStatistics) { expect_cluster_statistics_transferred(true); }

TEST(Transfer, ScalarLookupTableMatchesDirectEvaluation) {
  const Scene scene = make_scene(true);
  TransferOptions options;
  auto table = transfer_colors(scene.source, {}, scene.example, options);
  options.scalar_lookup_table = false;
  auto direct = transfer_colors(scene.source, {}, scene.example, options);
  ASSERT_TRUE(table.ok() && direct.ok());
  float worst = 0;
  for (size_t i = 0; i < table->data.size(); ++i) worst = std::max(worst, std::abs(table->data[i] - direct->data[i]));
  EXPECT_LT(worst, 0.5f / 255.0f);
}

TEST(Transfer, OneExampleFitServesSeveralSources) {
  // A bake fits an example's clusters once for all its objects: each transfer must be the one a
  // fresh fit would give, scalar and colour sources alike, whatever was transferred before.
  const Scene grey = make_scene(true), colour = make_scene(false);
  const TransferOptions options;
  auto fitted = fit_example_colours(grey.example, options);
  ASSERT_TRUE(fitted.ok()) << fitted.error().message;
  EXPECT_EQ(fitted->lab.size(), grey.example.rgb.size());
  EXPECT_GE(fitted->fit.clusters.size(), 2u);
  TransferReport shared_report, fresh_report;
  auto a = transfer_colors(grey.source, {}, *fitted, options, &shared_report);
  auto b = transfer_colors(colour.source, {}, *fitted, options);
  auto a_fresh = transfer_colors(grey.source, {}, grey.example, options, &fresh_report);
  auto b_fresh = transfer_colors(colour.source, {}, grey.example, options);
  ASSERT_TRUE(a.ok() && b.ok() && a_fresh.ok() && b_fresh.ok());
  EXPECT_EQ(a->data, a_fresh->data);
  EXPECT_EQ(b->data, b_fresh->data);
  EXPECT_EQ(shared_report.example.clusters.size(), fresh_report.example.clusters.size());
  TransferOptions bad = options;
  bad.threshold = 1.5f;
  EXPECT_EQ(fit_example_colours(grey.example, bad).error().code, Errc::invalid_argument);
}

TEST(Transfer, DeterministicAcrossThreadCounts) {
  const Scene scene = make_scene(false);
  std::vector<float> one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    auto r = transfer_colors(scene.source, {}, scene.example, TransferOptions{});
    ASSERT_TRUE(r.ok());
    one = r->data;
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 4);
    auto r = transfer_colors(scene.source, {}, scene.example, TransferOptions{});
    ASSERT_TRUE(r.ok());
    two = r->data;
  }
  EXPECT_EQ(one, two);
}

TEST(Transfer, ReinhardMatchesGlobalStatistics) {
  const Scene scene = make_scene(false);
  TransferOptions options;
  options.method = TransferOptions::Method::reinhard;
  TransferReport report;
  auto out = transfer_colors(scene.source, {}, scene.example, options, &report);
  ASSERT_TRUE(out.ok());
  ASSERT_EQ(report.source.clusters.size(), 1u);
  ASSERT_EQ(report.example.clusters.size(), 1u);
  const size_t n = out->data.size() / 3;
  for (int j = 0; j < 3; ++j) {
    double s = 0;
    for (size_t i = 0; i < n; ++i) s += rgb_to_lab({out->data[i * 3], out->data[i * 3 + 1], out->data[i * 3 + 2]})[j];
    EXPECT_NEAR(s / n, report.example.clusters[0].mean[j], 0.03);
  }
}

TEST(Transfer, RegionMaskLeavesOutsideBlack) {
  const Scene scene = make_scene(true);
  std::vector<uint8_t> region(scene.source.grid.voxel_count(), 0);
  for (size_t i = 0; i < region.size() / 2; ++i) region[i] = 1;
  auto out = transfer_colors(scene.source, region, scene.example, TransferOptions{});
  ASSERT_TRUE(out.ok());
  for (size_t i = region.size() / 2; i < region.size(); ++i)
    ASSERT_EQ(out->data[i * 3] + out->data[i * 3 + 1] + out->data[i * 3 + 2], 0.0f);
  float inside = 0;
  for (size_t i = 0; i < region.size() / 2; ++i) inside += out->data[i * 3];
  EXPECT_GT(inside, 0.0f);
}

TEST(Transfer, RejectsBadInput) {
  Scene scene = make_scene(true);
  TransferOptions options;
  options.threshold = 0.0f;
  EXPECT_EQ(transfer_colors(scene.source, {}, scene.example, options).error().code, Errc::invalid_argument);
  options.threshold = 1.0f;
  EXPECT_FALSE(transfer_colors(scene.source, {}, scene.example, options).ok());
  options.threshold = 0.05f;
  std::vector<uint8_t> empty(scene.source.grid.voxel_count(), 0);
  auto e = transfer_colors(scene.source, empty, scene.example, options);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("empty"), std::string::npos);
  Image flat = scene.example;
  std::fill(flat.rgb.begin(), flat.rgb.end(), 0.4f);
  auto f = transfer_colors(scene.source, {}, flat, options);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("no colour variance"), std::string::npos);
  Volume nan = scene.source;
  nan.data[nan.grid.index(3, 2, 1)] = std::nanf("");
  auto n = transfer_colors(nan, {}, scene.example, options);
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.error().message.find("NaN voxel at (3,2,1)"), std::string::npos) << n.error().message;
  nan.data[nan.grid.index(3, 2, 1)] = INFINITY;
  EXPECT_FALSE(transfer_colors(nan, {}, scene.example, options).ok());
}

TEST(Distance, SlicedWassersteinBasics) {
  const Scene scene = make_scene(false);
  const auto& a = scene.example.rgb;
  EXPECT_NEAR(sliced_wasserstein_lab(a, a, 32, 4000), 0.0, 1e-9);
  const double d = sliced_wasserstein_lab(a, scene.source.data, 32, 4000);
  EXPECT_GT(d, 0.05);
  EXPECT_NEAR(d, sliced_wasserstein_lab(scene.source.data, a, 32, 4000), 1e-6);  // symmetric
  // A pure shift by t along l moves every 1D projection by |t * dir_l|; averaged over the
  // (near-uniform) directions that is t / 2.
  std::vector<float> lab_shifted;
  for (size_t i = 0; i < a.size() / 3; ++i) {
    Lab lab = rgb_to_lab({a[i * 3], a[i * 3 + 1], a[i * 3 + 2]});
    lab[0] += 0.2f;
    const auto rgb = lab_to_rgb(lab);
    lab_shifted.insert(lab_shifted.end(), rgb.begin(), rgb.end());
  }
  EXPECT_NEAR(sliced_wasserstein_lab(a, lab_shifted, 64, 4000), 0.1, 0.01);
}

TEST(Report, JsonAndSvgCarryTheFit) {
  const Scene scene = make_scene(true);
  TransferReport report;
  ASSERT_TRUE(transfer_colors(scene.source, {}, scene.example, TransferOptions{}, &report).ok());
  const std::string json = transfer_report_json(report);
  EXPECT_NE(json.find("\"source_to_example\""), std::string::npos);
  EXPECT_NE(json.find("\"sigma\""), std::string::npos);
  const std::string svg = transfer_plot_svg(report);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_GE(std::count(svg.begin(), svg.end(), 'p'), 4);
}

}  // namespace
}  // namespace limner
