// Colour transfer on examples it was not tuned on: example shrinking keeps the colour statistics,
// the output follows the example's distribution where source clusters overlap, and the colour
// stays a function of the source value (paper Eq. 2 and 3).
#include <gtest/gtest.h>

#include <fstream>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "../../baker/src/color/marginals.h"
#include "limner/color_transfer.h"

namespace limner {
namespace {

struct LabMoments {
  std::array<double, 3> mean{}, sigma{};
};

LabMoments moments(const Image& image) {
  std::array<double, 3> s{}, s2{};
  size_t n = 0;
  for (size_t p = 0; p < image.rgb.size() / 3; ++p) {
    if (!image.mask.empty() && !image.mask[p]) continue;
    const Lab c = rgb_to_lab({image.rgb[p * 3], image.rgb[p * 3 + 1], image.rgb[p * 3 + 2]});
    for (size_t j = 0; j < 3; ++j) s[j] += c[j], s2[j] += double(c[j]) * c[j];
    ++n;
  }
  LabMoments m;
  for (size_t j = 0; j < 3; ++j) {
    m.mean[j] = s[j] / double(n);
    m.sigma[j] = std::sqrt(std::max(0.0, s2[j] / double(n) - m.mean[j] * m.mean[j]));
  }
  return m;
}

// Within 2%: each channel's sigma to 2% of itself, each mean to 2% of the channel's sigma (the
// alpha and beta means lie near 0, so a share of the mean itself would say nothing).
void expect_statistics_kept(const Image& full, int max_pixels, const std::string& name) {
  const Image shrunk = shrink_example(full, max_pixels);
  ASSERT_LE(int64_t(shrunk.width) * shrunk.height, max_pixels) << name;
  ASSERT_GT(int64_t(shrunk.width) * shrunk.height, max_pixels / 4) << name;  // the smallest factor that fits
  const LabMoments a = moments(full), b = moments(shrunk);
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(b.sigma[j] / a.sigma[j], 1.0, 0.02) << name << " sigma, channel " << j << ", max " << max_pixels;
    EXPECT_NEAR(b.mean[j], a.mean[j], 0.02 * a.sigma[j]) << name << " mean, channel " << j << ", max " << max_pixels;
  }
}

Image read(const std::string& path, bool alpha = false) {
  auto image = read_image(path, alpha);
  EXPECT_TRUE(image.ok()) << (image.ok() ? "" : image.error().message);
  return image.ok() ? std::move(*image) : Image{};
}

TEST(ShrinkExample, KeepsLabMeansAndSigmaOnRealImages) {
  const std::string data = LIMNER_SHARED_DATA;
  if (!std::ifstream(data + "/colour/cptac_brca_he_wsi_1680x1547.png"))
    GTEST_SKIP() << "the shared real data is not beside this checkout (" << data << ")";
  // The H&E slide restricted to its tissue (glass and padding out), as bench/color_transfer does.
  Image he = read(data + "/colour/cptac_brca_he_wsi_1680x1547.png");
  ASSERT_GT(he.width, 0);
  he.mask.resize(size_t(he.width) * he.height);
  for (size_t p = 0; p < he.mask.size(); ++p) {
    const float* c = &he.rgb[p * 3];
    he.mask[p] = std::min({c[0], c[1], c[2]}) < 0.85f && std::max({c[0], c[1], c[2]}) > 0.05f;
  }
  // At the bake's default of 65536 pixels: the slide shrinks by 7, the photos by 2. (Far smaller
  // subsamples miss 2% by sampling error alone: the bricks' sigma_l is off 5% at factor 3.)
  expect_statistics_kept(he, 65536, "H&E slide");
  for (const char* photo : {"embark_unsplash_1.jpg", "embark_unsplash_2.jpg", "embark_unsplash_3.jpg"})
    expect_statistics_kept(read(data + "/textures/" + photo), 65536, photo);
  expect_statistics_kept(read(data + "/textures/embark_unsplash_bricks.png", true), 65536, "bricks, alpha mask");
  // Visible Woman cryosection slices (Debian insighttoolkit5-examples, installed by scripts/setup).
  const std::string itk = "/usr/share/doc/insighttoolkit5-examples/examples/Data/";
  for (const char* slice : {"VisibleWomanHeadSlice.png", "VisibleWomanEyeSlice.png"}) {
    const Image vw = read(itk + slice);
    ASSERT_GT(vw.width, 0) << slice;
    expect_statistics_kept(vw, 8192, slice);  // factor 2 on these ~140 x 160 slices
  }
}

TEST(ShrinkExample, TakesEachBlocksCentrePixelAndItsMask) {
  Image image;
  image.width = 10, image.height = 7;
  for (int p = 0; p < image.width * image.height; ++p)
    image.rgb.insert(image.rgb.end(), {p / 100.0f, 0.5f, 1.0f - p / 100.0f});
  image.mask.resize(size_t(image.width) * image.height);
  for (size_t p = 0; p < image.mask.size(); ++p) image.mask[p] = p % 3 == 0;
  EXPECT_EQ(example_shrink_factor(10, 7, 70), 1);
  EXPECT_EQ(example_shrink_factor(10, 7, 69), 2);
  EXPECT_EQ(example_shrink_factor(10, 7, 7), 3);  // 3x2 = 6 pixels fit, though 3 < sqrt(70 / 7)
  EXPECT_EQ(example_shrink_factor(10, 7, 5), 4);
  const Image same = shrink_example(image, 70);
  EXPECT_EQ(same.rgb, image.rgb);
  const Image s = shrink_example(image, 20);  // factor 2: 5x3
  ASSERT_EQ(s.width, 5);
  ASSERT_EQ(s.height, 3);
  ASSERT_EQ(s.mask.size(), 15u);
  // Each output pixel is one pixel of its own 2x2 block (not an average), with that pixel's mask.
  std::set<int> places;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      const size_t to = size_t(y) * 5 + size_t(x);
      const int p = int(std::lround(s.rgb[to * 3] * 100.0f)), px = p % 10, py = p / 10;
      EXPECT_EQ(px / 2, x);
      EXPECT_EQ(py / 2, y);
      for (size_t c = 0; c < 3; ++c) EXPECT_EQ(s.rgb[to * 3 + c], image.rgb[size_t(p) * 3 + c]);
      EXPECT_EQ(s.mask[to], image.mask[size_t(p)]);
      places.insert((py % 2) * 2 + px % 2);
    }
  EXPECT_GT(places.size(), 1u);  // not one fixed place per block (that aliases with regular patterns)
}

TEST(Marginals, MapOneDistributionOntoAnother) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> g(0, 1);
  std::vector<float> output, example;
  for (int i = 0; i < 20000; ++i) {
    output.insert(output.end(), {u(rng), 2 * u(rng), -u(rng)});
    example.insert(example.end(), {-1 + 0.3f * g(rng), 0.1f * g(rng), 0.5f + 0.02f * g(rng)});
  }
  const color::MarginalMap map = color::match_marginals(output, example);
  ASSERT_FALSE(map.empty());
  // A uniform on [0,1] mapped onto N(-1, 0.3): its quartiles land on the normal's.
  const float z75 = 0.6745f;
  EXPECT_NEAR(map.apply({0.5f, 1.0f, -0.5f})[0], -1.0f, 0.01f);
  EXPECT_NEAR(map.apply({0.75f, 1.5f, -0.25f})[0], -1.0f + 0.3f * z75, 0.015f);
  EXPECT_NEAR(map.apply({0.25f, 0.5f, -0.75f})[1], -0.1f * z75, 0.005f);
  EXPECT_NEAR(map.apply({0.25f, 0.5f, -0.25f})[2], 0.5f + 0.02f * z75, 0.002f);  // beta falls as its input rises
  // Non-decreasing per channel, and constant beyond the ends (the example's range is kept).
  float previous = -1e9f;
  for (int k = -10; k <= 110; ++k) {
    const float v = map.apply({k / 100.0f, 0, 0})[0];
    EXPECT_GE(v, previous);
    previous = v;
  }
  EXPECT_EQ(map.apply({-5, 0, 0})[0], map.apply({-1, 0, 0})[0]);

  // A plateau (30% of the output at one value) maps to the median of the example share it stands for.
  std::vector<float> plateau;
  for (int i = 0; i < 10000; ++i) plateau.insert(plateau.end(), {i < 3000 ? 0.0f : 1.0f + i, 0.0f + i, 0.0f + i});
  std::vector<float> ramp;
  for (int i = 0; i < 10000; ++i) ramp.insert(ramp.end(), {i / 10000.0f, i / 10000.0f, i / 10000.0f});
  EXPECT_NEAR(color::match_marginals(plateau, ramp).apply({0, 0, 0})[0], 0.15f, 0.002f);
}

// A scalar source whose two clusters overlap (a wide dark one and a narrow one on its flank, the
// case of tissue classes in MRI), coloured from an example of two well separated colours.
struct OverlapScene {
  Volume source;
  Image example;
};

OverlapScene overlap_scene(std::array<int64_t, 3> dims = {60, 50, 20}) {
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0, 1);
  OverlapScene s;
  s.source.grid.dims = dims;
  s.source.channels = 1;
  s.source.stored_type = VoxelType::f32;
  for (int64_t i = 0; i < s.source.grid.voxel_count(); ++i)
    s.source.data.push_back(i % 10 < 6 ? 400.0f + 80.0f * g(rng) : 520.0f + 25.0f * g(rng));
  s.example.width = 200, s.example.height = 100;
  for (int p = 0; p < 20000; ++p) {
    const Lab lab = p % 10 < 6 ? Lab{-0.45f + 0.06f * g(rng), 0.12f + 0.02f * g(rng), 0.05f + 0.01f * g(rng)}
                               : Lab{-1.3f + 0.08f * g(rng), 0.02f + 0.02f * g(rng), -0.03f + 0.01f * g(rng)};
    const auto rgb = lab_to_rgb(lab);
    for (float v : rgb) s.example.rgb.push_back(std::clamp(v, 0.0f, 1.0f));
  }
  return s;
}

TEST(Transfer, OutputFollowsTheExampleWhereSourceClustersOverlap) {
  const OverlapScene scene = overlap_scene();
  TransferOptions options;
  options.method = TransferOptions::Method::reinhard;
  auto reinhard = transfer_colors(scene.source, {}, scene.example, options);
  options.method = TransferOptions::Method::clusters;
  TransferReport report;
  auto clusters = transfer_colors(scene.source, {}, scene.example, options, &report);
  ASSERT_TRUE(reinhard.ok() && clusters.ok());
  ASSERT_GE(report.example.clusters.size(), 2u);
  const double sw_reinhard = sliced_wasserstein_lab(scene.example.rgb, reinhard->data);
  const double sw_clusters = sliced_wasserstein_lab(scene.example.rgb, clusters->data);
  EXPECT_LT(sw_clusters, 0.5 * sw_reinhard) << "clusters " << sw_clusters << ", Reinhard " << sw_reinhard;
  Image result;
  result.width = int(clusters->data.size() / 3), result.height = 1, result.rgb = clusters->data;
  const LabMoments want = moments(scene.example), got = moments(result);
  for (size_t j = 0; j < 3; ++j) EXPECT_NEAR(got.sigma[j] / want.sigma[j], 1.0, 0.1) << "channel " << j;
}

// Paper Eq. 2 and 3: the colour depends on the source value alone, not on where the voxel is.
TEST(Transfer, ColourIsAFunctionOfTheSourceValue) {
  std::mt19937 rng(2);
  const OverlapScene scene = overlap_scene({30, 20, 10});
  Volume scalar = scene.source;  // 40 distinct values, scattered over the volume
  for (float& v : scalar.data) v = 300.0f + 10.0f * float(std::clamp(int(std::lround((v - 300.0f) / 10.0f)), 0, 39));
  Volume colour;  // 12 distinct colours, scattered
  colour.grid = scalar.grid;
  colour.channels = 3;
  colour.stored_type = VoxelType::rgb8;
  for (int64_t i = 0; i < colour.grid.voxel_count(); ++i) {
    const int k = int(rng() % 12);
    colour.data.insert(colour.data.end(), {k / 12.0f, 0.2f + 0.05f * float(k % 4), 0.9f - 0.06f * float(k % 5)});
  }
  for (bool table : {true, false})
    for (bool marginals : {true, false})
      for (const Volume* source : {&scalar, &colour}) {
        TransferOptions options;
        options.scalar_lookup_table = table;
        options.match_marginals = marginals;
        auto out = transfer_colors(*source, {}, scene.example, options);
        ASSERT_TRUE(out.ok());
        const size_t ch = size_t(source->channels);
        std::map<std::vector<float>, std::array<float, 3>> seen;
        size_t checked = 0;
        for (size_t i = 0; i < out->data.size() / 3; ++i) {
          const std::vector<float> key(source->data.begin() + ptrdiff_t(i * ch),
                                       source->data.begin() + ptrdiff_t(i * ch + ch));
          const std::array<float, 3> rgb{out->data[i * 3], out->data[i * 3 + 1], out->data[i * 3 + 2]};
          const auto [it, first] = seen.emplace(key, rgb);
          if (!first) {
            ASSERT_EQ(it->second, rgb) << "voxel " << i << (ch == 1 ? " scalar" : " colour") << " source";
          }
          checked += !first;
        }
        EXPECT_LE(seen.size(), ch == 1 ? 40u : 12u);
        EXPECT_GT(checked, out->data.size() / 3 - 100);
        // And it is not one colour for all: distinct source values get distinct colours.
        std::set<std::array<float, 3>> colours;
        for (const auto& [key, rgb] : seen) colours.insert(rgb);
        EXPECT_GT(colours.size(), seen.size() / 2);
      }
}

}  // namespace
}  // namespace limner
