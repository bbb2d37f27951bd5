// Solid synthesis from a 2D example, on synthetic examples whose answers are exact: the palette
// and its proportions, coherence against noise, the guide deciding where each material lies, and
// the texture-contrast statistic that picks the sample's source.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "limner/solid.h"

namespace limner {
namespace {

// Two colours in blobs about 8 px across: a smooth random field on an 8 px lattice, thresholded.
Image blob_example(int side, uint64_t seed) {
  const int cells = side / 8 + 2;
  std::vector<float> field(size_t(cells) * size_t(cells));
  for (float& f : field) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    f = float(seed >> 40) / float(1 << 24);
  }
  Image im;
  im.width = im.height = side;
  im.rgb.resize(size_t(side) * size_t(side) * 3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const float fx = float(x) / 8, fy = float(y) / 8;
      const int ix = int(fx), iy = int(fy);
      const float tx = fx - float(ix), ty = fy - float(iy);
      auto at = [&](int i, int j) { return field[size_t(j) * size_t(cells) + size_t(i)]; };
      const float v = (1 - ty) * ((1 - tx) * at(ix, iy) + tx * at(ix + 1, iy)) +
                      ty * ((1 - tx) * at(ix, iy + 1) + tx * at(ix + 1, iy + 1));
      const float c = v > 0.5f ? 1.0f : 0.0f;
      for (int k = 0; k < 3; ++k) im.rgb[(size_t(y) * size_t(side) + size_t(x)) * 3 + size_t(k)] = c;
    }
  return im;
}

double white_share(const std::vector<float>& rgb) {
  size_t white = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) white += rgb[i] > 0.5f;
  return double(white) / double(rgb.size() / 3);
}

SolidOptions small_solid() {
  SolidOptions o;
  o.size = {32, 32, 32};
  return o;
}

TEST(SolidSynthesis, KeepsThePaletteAndItsProportions) {
  const Image ex = blob_example(64, 7);
  SolidReport report;
  auto solid = synthesize_solid(ex, small_solid(), &report);
  ASSERT_TRUE(solid.ok()) << solid.error().message;
  EXPECT_EQ(solid->channels, 3);
  EXPECT_EQ(solid->grid.dims, (std::array<int64_t, 3>{32, 32, 32}));
  for (float v : solid->data) ASSERT_TRUE(v == 0.0f || v == 1.0f) << v;  // only the example's colours
  EXPECT_NEAR(white_share(solid->data), white_share(ex.rgb), 0.01);
  EXPECT_GT(report.searches, 0);
  EXPECT_EQ(report.level_seconds.size(), 3u);
}

TEST(SolidSynthesis, SlicesAreCoherentNotNoise) {
  const Image ex = blob_example(64, 11);
  auto solid = synthesize_solid(ex, small_solid());
  ASSERT_TRUE(solid.ok()) << solid.error().message;
  // Neighbours along each axis agree as often as in the example (blobs: ~0.9), not as in noise of
  // the same proportions (~0.5).
  const auto d = solid->grid.dims;
  auto at = [&](int64_t x, int64_t y, int64_t z) { return solid->data[size_t(x + d[0] * (y + d[1] * z)) * 3]; };
  size_t same = 0, pairs = 0;
  for (int64_t z = 0; z < d[2]; ++z)
    for (int64_t y = 0; y < d[1]; ++y)
      for (int64_t x = 0; x + 1 < d[0]; ++x) {
        same += at(x, y, z) == at(x + 1, y, z);
        same += at(y, x, z) == at(y, x + 1, z);
        same += at(y, z, x) == at(y, z, x + 1);
        pairs += 3;
      }
  EXPECT_GT(double(same) / double(pairs), 0.8);
}

TEST(SolidSynthesis, SameSeedSameSolidOtherSeedAnother) {
  const Image ex = blob_example(64, 3);
  SolidOptions o = small_solid();
  auto a = synthesize_solid(ex, o), b = synthesize_solid(ex, o);
  o.seed = 2;
  auto c = synthesize_solid(ex, o);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->data, b->data);
  EXPECT_NE(a->data, c->data);
}

TEST(SolidSynthesis, TheGuideDecidesWhereEachMaterialLies) {
  // Example: black left half, white right half; guide = the pixel's colour. Solid guide: 0 in
  // the lower half (z < 16), 1 in the upper half.
  Image ex = blob_example(64, 5);
  SolidOptions o = small_solid();
  o.example_guide.resize(size_t(64 * 64));
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float c = x < 32 ? 0.0f : 1.0f;
      for (int k = 0; k < 3; ++k) ex.rgb[(size_t(y) * 64 + size_t(x)) * 3 + size_t(k)] = c;
      o.example_guide[size_t(y) * 64 + size_t(x)] = c;
    }
  o.solid_guide.resize(32 * 32 * 32);
  for (size_t v = 0; v < o.solid_guide.size(); ++v) o.solid_guide[v] = v / (32 * 32) < 16 ? 0.0f : 1.0f;
  auto solid = synthesize_solid(ex, o);
  ASSERT_TRUE(solid.ok()) << solid.error().message;
  size_t agree = 0;
  for (size_t v = 0; v < o.solid_guide.size(); ++v) agree += (solid->data[3 * v] > 0.5f) == (o.solid_guide[v] > 0.5f);
  EXPECT_GT(double(agree) / double(o.solid_guide.size()), 0.9);
}

TEST(SolidSynthesis, OnePreparedExampleServesSeveralSolids) {
  // The bake prepares an example once for every object that uses it: each solid must be the one
  // a fresh preparation would give, whatever was synthesized from it before.
  const Image ex = blob_example(64, 9);
  SolidOptions a = small_solid(), b = small_solid();
  b.seed = 5, b.size = {64, 32, 32};
  auto prepared = prepare_example(ex, a);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  auto first = synthesize_solid(**prepared, a), second = synthesize_solid(**prepared, b);
  auto again = synthesize_solid(**prepared, a);
  ASSERT_TRUE(first.ok() && second.ok() && again.ok());
  EXPECT_EQ(first->data, synthesize_solid(ex, a)->data);
  EXPECT_EQ(second->data, synthesize_solid(ex, b)->data);
  EXPECT_EQ(again->data, first->data);
  EXPECT_NE(second->data.size(), first->data.size());
  // Options the preparation depends on must match it.
  SolidOptions other = a;
  other.neighbourhood = 5;
  auto refused = synthesize_solid(**prepared, other);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, Errc::invalid_argument);
  EXPECT_NE(refused.error().message.find("prepared"), std::string::npos) << refused.error().message;
  SolidOptions guided = a;
  guided.example_guide.assign(64 * 64, 0.0f);
  guided.solid_guide.assign(32 * 32 * 32, 0.0f);
  EXPECT_FALSE(synthesize_solid(**prepared, guided).ok());  // prepared unguided
}

TEST(SolidSynthesis, RefusesWhatItCannotSynthesize) {
  auto tiny = synthesize_solid(blob_example(40, 1), small_solid());
  ASSERT_FALSE(tiny.ok());
  EXPECT_EQ(tiny.error().code, Errc::bad_input);
  EXPECT_NE(tiny.error().message.find("40x40"), std::string::npos) << tiny.error().message;
  SolidOptions odd = small_solid();
  odd.size = {30, 32, 32};
  auto r = synthesize_solid(blob_example(64, 1), odd);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("along x"), std::string::npos) << r.error().message;
  SolidOptions guide = small_solid();
  guide.example_guide.assign(10, 0.0f);
  guide.solid_guide.assign(32 * 32 * 32, 0.0f);
  EXPECT_FALSE(synthesize_solid(blob_example(64, 1), guide).ok());
}

TEST(TextureContrast, IsTheRegionSpreadOverTheRobustRange) {
  // Values 0..99 once each: the 1st and 99th percentiles of every 8th value.
  std::vector<float> ramp(800);
  for (size_t i = 0; i < ramp.size(); ++i) ramp[i] = float(i / 8);
  const auto range = robust_range(ramp);
  EXPECT_FLOAT_EQ(range[0], 0.0f);
  EXPECT_FLOAT_EQ(range[1], 98.0f);
  const std::vector<float> two_levels{10, 30, 10, 30};  // standard deviation 10
  EXPECT_NEAR(texture_contrast(two_levels, 0, 100), 0.1, 1e-9);
  const std::vector<float> flat(50, 42.0f);
  EXPECT_EQ(texture_contrast(flat, 0, 100), 0.0);
  EXPECT_EQ(texture_contrast({}, 0, 100), 0.0);
  EXPECT_EQ(texture_contrast(two_levels, 5, 5), 0.0);
}

}  // namespace
}  // namespace limner
