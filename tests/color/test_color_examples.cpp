// Colour transfer on examples it was not tuned on: example shrinking keeps the colour statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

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
  for (int p = 0; p < image.width * image.height; ++p) image.rgb.insert(image.rgb.end(), {p / 100.0f, 0.5f, 1.0f - p / 100.0f});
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

}  // namespace
}  // namespace limner
