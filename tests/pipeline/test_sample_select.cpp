// Texture features and the whole-dataset sample search, on synthetic volumes with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "limner/pipeline.h"

namespace limner {
namespace {

FeatureField field_of(std::array<int64_t, 3> d, auto value) {
  FeatureField f;
  f.dims = d;
  f.values.resize(size_t(d[0] * d[1] * d[2]));
  for (int64_t z = 0; z < d[2]; ++z)
    for (int64_t y = 0; y < d[1]; ++y)
      for (int64_t x = 0; x < d[0]; ++x) f.values[size_t((z * d[1] + y) * d[0] + x)] = float(value(x, y, z));
  return f;
}

bool inside(const Box& b, std::array<int64_t, 3> lo, std::array<int64_t, 3> hi) {
  for (size_t a = 0; a < 3; ++a)
    if (b.origin[a] < lo[a] || b.origin[a] + b.size[a] > hi[a]) return false;
  return true;
}

TEST(TextureFeatures, KnownAnswersInTwoAndThreeDimensions) {
  // Columns alternating 0 and 1: every forward x difference is 1, lag-4 differences are 0.
  Image img;
  img.width = 16, img.height = 8;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) img.rgb.push_back(float(x % 2));
  const TextureFeatures f = features_of_image(img);
  EXPECT_NEAR(f.mean, 0.5, 1e-6);
  EXPECT_NEAR(f.sigma, 0.5, 1e-6);
  EXPECT_NEAR(f.histogram[0], 0.5, 1e-9);
  EXPECT_NEAR(f.histogram[15], 0.5, 1e-9);
  EXPECT_NEAR(f.gradient, 15.0 / 16.0, 1e-6);  // the last column has no right neighbour
  EXPECT_NEAR(f.gradient_histogram[7], 15.0 / 16.0, 1e-9);
  EXPECT_NEAR(f.contrast, 0.0, 1e-9);
  // The same pattern as a volume, x alternating: the 3D gradient is scaled to the slice's.
  const FeatureField v = field_of({16, 8, 8}, [](int64_t x, int64_t, int64_t) { return double(x % 2); });
  const TextureFeatures g = features_of_box(v, Box{{0, 0, 0}, {14, 8, 8}});
  EXPECT_NEAR(g.gradient, std::sqrt(2.0 / 3.0), 1e-6);
  EXPECT_NEAR(g.contrast, 0.0, 1e-9);
  EXPECT_NEAR(feature_distance(f, f), 0.0, 1e-12);
  EXPECT_GT(feature_distance(f, g), 0.1);
}

TEST(TextureFeatures, CellTablesEqualDirectSumsOnAlignedBoxes) {
  std::mt19937 rng(4);
  const FeatureField f =
      field_of({37, 29, 23}, [&](int64_t, int64_t, int64_t) { return double(rng() % 1000) / 999.0; });
  const VolumeCells cells = build_volume_cells(f, 4);
  EXPECT_EQ(cells.cells, (std::array<int64_t, 3>{10, 8, 6}));
  for (const auto& [c0, c1] : {std::pair<std::array<int64_t, 3>, std::array<int64_t, 3>>{{0, 0, 0}, {10, 8, 6}},
                               {{2, 1, 3}, {7, 8, 6}},
                               {{9, 0, 0}, {10, 1, 1}}}) {
    Box b;
    for (size_t a = 0; a < 3; ++a) {
      b.origin[a] = c0[a] * 4;
      b.size[a] = std::min(c1[a] * 4, f.dims[a]) - b.origin[a];
    }
    const TextureFeatures direct = features_of_box(f, b), table = cells.box_sums(c0, c1).features();
    EXPECT_NEAR(table.mean, direct.mean, 1e-9);
    EXPECT_NEAR(table.sigma, direct.sigma, 1e-9);
    EXPECT_NEAR(table.gradient, direct.gradient, 1e-9);
    EXPECT_NEAR(table.contrast, direct.contrast, 1e-9);
    for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(table.histogram[i], direct.histogram[i], 1e-9);
    for (size_t i = 0; i < 8; ++i) EXPECT_NEAR(table.gradient_histogram[i], direct.gradient_histogram[i], 1e-9);
  }
}

// Two halves with the same intensity histogram (half 0.3, half 0.7): voxel noise for x < 48,
// 8-voxel blocks for x >= 48. Only spatial statistics tell them apart.
FeatureField noise_and_blocks() {
  std::mt19937 rng(11);
  return field_of({96, 48, 48}, [&](int64_t x, int64_t y, int64_t z) {
    const bool high = x < 48 ? (rng() & 1) : ((x / 8 + y / 8 + z / 8) & 1);
    return high ? 0.7 : 0.3;
  });
}

TEST(SampleSearch, SpatialStatisticsFindTheMatchingTexture) {
  const FeatureField f = noise_and_blocks();
  const std::vector<uint8_t> everywhere(f.values.size(), 1);
  const VolumeCells cells = build_volume_cells(f);
  SampleSearch o;
  o.cube_size = 8;
  for (bool blocks : {false, true}) {
    const TextureFeatures target = features_of_box(f, Box{{blocks ? 56 : 8, 8, 8}, {32, 32, 32}});
    const SampleChoice c = search_sample(cells, everywhere, target, o);
    ASSERT_GT(c.box.voxel_count(), 0);
    EXPECT_TRUE(inside(c.box, {blocks ? 48 : 0, 0, 0}, {blocks ? 96 : 48, 48, 48})) << blocks;
    EXPECT_EQ(c.pass, 1);
    EXPECT_LT(c.distance, 0.1);
    for (size_t a = 0; a < 3; ++a) EXPECT_GE(c.box.size[a], 16);
  }
  // The intensity statistics alone cannot tell: mean and histogram agree within noise.
  const TextureFeatures a = features_of_box(f, Box{{0, 0, 0}, {48, 48, 48}});
  const TextureFeatures b = features_of_box(f, Box{{48, 0, 0}, {48, 48, 48}});
  EXPECT_NEAR(a.mean, b.mean, 0.01);
  EXPECT_GT(std::abs(a.gradient - b.gradient), 0.2);
}

TEST(SampleSearch, PrefersTheRegionThenItsNeighbourhood) {
  // One texture everywhere: only the region terms decide.
  std::mt19937 rng(5);
  const FeatureField f = field_of({80, 80, 80}, [&](int64_t, int64_t, int64_t) { return double(rng() % 256) / 255.0; });
  const VolumeCells cells = build_volume_cells(f);
  const TextureFeatures target = features_of_box(f, Box{{0, 0, 0}, {80, 80, 80}});
  SampleSearch o;
  o.cube_size = 8;
  // A 40^3 block region: pass 1, a box inside it, the largest that fits (at most 4C = 32).
  std::vector<uint8_t> block(f.values.size(), 0);
  for (int64_t z = 36; z < 76; ++z)
    for (int64_t y = 4; y < 44; ++y)
      for (int64_t x = 20; x < 60; ++x) block[size_t((z * 80 + y) * 80 + x)] = 1;
  SampleChoice c = search_sample(cells, block, target, o);
  EXPECT_EQ(c.pass, 1);
  EXPECT_GE(c.inside, 0.9);
  EXPECT_TRUE(inside(c.box, {16, 0, 32}, {64, 48, 80}));
  EXPECT_EQ(c.box.voxel_count(), 32 * 32 * 32);
  // A thin shell (2 voxels) of a ball: no box is mostly inside; pass 2 keeps to the shell.
  std::vector<uint8_t> shell(f.values.size(), 0);
  int64_t shell_voxels = 0;
  for (int64_t z = 0; z < 80; ++z)
    for (int64_t y = 0; y < 80; ++y)
      for (int64_t x = 0; x < 80; ++x) {
        const double r = std::sqrt(double((x - 40) * (x - 40) + (y - 40) * (y - 40) + (z - 40) * (z - 40)));
        shell_voxels += shell[size_t((z * 80 + y) * 80 + x)] = r >= 30 && r < 32;
      }
  c = search_sample(cells, shell, target, o);
  EXPECT_EQ(c.pass, 2);
  EXPECT_GT(c.inside, 1.5 * double(shell_voxels) / double(f.values.size()));  // better than anywhere
  EXPECT_GT(c.near, 0.8);                                                     // within C of the shell, mostly
  for (size_t a = 0; a < 3; ++a) EXPECT_GE(c.box.size[a], 16);
}

TEST(SampleSearch, RefusesOnlyAVolumeSmallerThanTwoCubes) {
  const FeatureField f = field_of({40, 40, 15}, [](int64_t x, int64_t, int64_t) { return double(x) / 40.0; });
  const VolumeCells cells = build_volume_cells(f);
  SampleSearch o;
  o.cube_size = 8;
  const std::vector<uint8_t> none(f.values.size(), 0);  // an empty region is no reason to refuse
  EXPECT_EQ(search_sample(cells, none, TextureFeatures{}, o).box.voxel_count(), 0);  // 15 < 16 along z
  o.cube_size = 7;
  const SampleChoice c = search_sample(cells, none, TextureFeatures{}, o);
  EXPECT_EQ(c.box.size[2], 15);  // the whole axis
  EXPECT_GE(c.box.size[0], 14);
}

}  // namespace
}  // namespace limner
