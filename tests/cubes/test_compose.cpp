#include <gtest/gtest.h>

#include "limner/cubes.h"
#include "synthetic.h"

namespace limner {
namespace {

TEST(Compose, ExactScaleCopiesTexelsByTheTiling) {
  const Volume sample = test::smooth_field(32, 3, 4);
  auto set = naive_cubes(sample, 8, 2, 3);
  ASSERT_TRUE(set.ok());
  auto tiling = make_tiling({3, 2, 2}, 2, 4);
  ASSERT_TRUE(tiling.ok());
  auto tex = compose(*set, *tiling, {20, 16, 9}, 8.0f);  // partial cells at the far borders
  ASSERT_TRUE(tex.ok()) << tex.error().message;
  EXPECT_EQ(tex->grid.dims, (std::array<int64_t, 3>{20, 16, 9}));
  for (int z = 0; z < 9; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 20; ++x) {
        const int cube = tiling->at(uint32_t(x / 8), uint32_t(y / 8), uint32_t(z / 8));
        const size_t t = size_t(((z % 8) * 8 + (y % 8)) * 8 + (x % 8));
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(tex->data[size_t((z * 16 + y) * 20 + x) * 3 + k], set->cube(cube)[t * 3 + k]);
      }
}

TEST(Compose, RenderScaleStretchesCubes) {
  const Volume sample = test::smooth_field(32, 1, 4);
  auto set = naive_cubes(sample, 8, 2, 3);
  ASSERT_TRUE(set.ok());
  auto tiling = tiling_for({32, 32, 32}, 16.0f, 2, 1);
  ASSERT_TRUE(tiling.ok());
  EXPECT_EQ(tiling->dims, (std::array<uint32_t, 3>{2, 2, 2}));
  auto tex = compose(*set, *tiling, {32, 32, 32}, 16.0f);
  ASSERT_TRUE(tex.ok());
  // Each cube spans 16 voxels: the values stay inside the cube's range and vary smoothly.
  const float* cube0 = set->cube(tiling->at(0, 0, 0));
  float lo = 1e9f, hi = -1e9f;
  for (size_t v = 0; v < 512; ++v) lo = std::min(lo, cube0[v]), hi = std::max(hi, cube0[v]);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const float t = tex->data[size_t((z * 32 + y) * 32 + x)];
        EXPECT_GE(t, lo - 1e-6f);
        EXPECT_LE(t, hi + 1e-6f);
      }
}

TEST(Compose, BadArgumentsAreErrors) {
  const Volume sample = test::smooth_field(32, 3, 4);
  auto set = naive_cubes(sample, 8, 2, 3);
  ASSERT_TRUE(set.ok());
  auto tiling = make_tiling({2, 2, 2}, 2, 4);
  ASSERT_TRUE(tiling.ok());
  EXPECT_FALSE(compose(*set, *tiling, {17, 8, 8}, 8.0f).ok());  // needs 3 cells on x
  EXPECT_FALSE(compose(*set, *tiling, {0, 8, 8}, 8.0f).ok());
  EXPECT_FALSE(compose(*set, *tiling, {8, 8, 8}, 0.0f).ok());
  auto t3 = make_tiling({2, 2, 2}, 3, 4);
  ASSERT_TRUE(t3.ok());
  EXPECT_FALSE(compose(*set, *t3, {8, 8, 8}, 8.0f).ok());
  EXPECT_FALSE(tiling_for({8, 0, 8}, 8.0f, 2, 1).ok());
}

TEST(Seams, RatioOfAContinuousFieldIsOne) {
  // A linear ramp: every neighbour difference is the same, at seams or not.
  Volume v;
  v.grid.dims = {24, 24, 24};
  v.channels = 1;
  v.data.resize(24 * 24 * 24);
  for (int z = 0; z < 24; ++z)
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) v.data[size_t((z * 24 + y) * 24 + x)] = float(x + y + z);
  SeamRatios r = measure_seams(v, 8);
  EXPECT_NEAR(r.face, 1.0, 1e-9);
  EXPECT_NEAR(r.edge, 1.0, 1e-9);
  EXPECT_GT(r.edge_pairs, 0);
  // A jump of 10 across the x = 8 and 16 planes raises the face ratio.
  for (int z = 0; z < 24; ++z)
    for (int y = 0; y < 24; ++y)
      for (int x = 8; x < 24; ++x) v.data[size_t((z * 24 + y) * 24 + x)] += x >= 16 ? 20.0f : 10.0f;
  r = measure_seams(v, 8);
  EXPECT_GT(r.face, 2.0);
}

TEST(Atlas, PackUnpackRoundTrip) {
  const Volume sample = test::smooth_field(32, 3, 4);
  auto set = naive_cubes(sample, 8, 2, 3);
  ASSERT_TRUE(set.ok());
  const CubeSet* sets[] = {&*set, &*set};
  auto atlas = pack_atlas_rgba8(sets, 11);
  ASSERT_TRUE(atlas.ok()) << atlas.error().message;
  const auto dims = atlas_dims(2, 11, 2);
  EXPECT_EQ(dims, (std::array<uint32_t, 3>{44, 44, 22}));
  EXPECT_EQ(atlas->size(), size_t(44) * 44 * 22 * 4);
  auto back = unpack_atlas_set(*atlas, dims, 11, 2, 1, 8);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->texels.size(), set->texels.size());
  for (size_t i = 0; i < back->texels.size(); ++i) ASSERT_NEAR(back->texels[i], set->texels[i], 0.5 / 255 + 1e-6);
  // The cube sits one texel inside the slot pack::atlas_slot gives; alpha is opaque; around it
  // the gutter holds the texel its +x neighbour in a tiling starts with; beyond, the slot is 0.
  const auto slot = pack::atlas_slot(1, 5, 11, 1);
  auto at = [&](uint32_t x, uint32_t y, uint32_t z) {
    return ((size_t(slot.z + z) * 44 + slot.y + y) * 44 + slot.x + x) * 4;
  };
  EXPECT_EQ((*atlas)[at(1, 1, 1) + 3], 255);
  EXPECT_NEAR((*atlas)[at(1, 1, 1)] / 255.0, set->cube(5)[0], 0.5 / 255 + 1e-6);
  const TexelSource right = gutter_source(5, {8, 0, 0}, 8, 2);
  EXPECT_EQ(pack::cube_faces(uint32_t(right.cube), 2).neg_x, pack::cube_faces(5, 2).pos_x);
  EXPECT_EQ(right.texel, (std::array<int, 3>{0, 0, 0}));
  EXPECT_NEAR((*atlas)[at(9, 1, 1)] / 255.0, set->cube(right.cube)[0], 0.5 / 255 + 1e-6);
  EXPECT_EQ((*atlas)[at(10, 1, 1) + 3], 0);
  EXPECT_FALSE(pack_atlas_rgba8(sets, 9).ok());                    // slot smaller than the cube and its gutter
  EXPECT_FALSE(unpack_atlas_set(*atlas, dims, 11, 2, 2, 8).ok());  // no third set
}

}  // namespace
}  // namespace limner

namespace limner {
namespace {

// At any scale, compose samples the tiled texture trilinearly across cube faces, edges and
// corners (as the runtime does through the atlas gutter), not clamped inside each cube.
TEST(Compose, ScaledTextureFiltersAcrossCubeFaces) {
  const Volume sample = test::smooth_field(40, 3, 8, 0.9);
  CubeSynthesisOptions o;
  o.cube_size = 8;
  auto set = synthesize_cubes(sample, o);
  ASSERT_TRUE(set.ok()) << set.error().message;
  auto tiling = make_tiling({4, 4, 4}, 2, 9);
  ASSERT_TRUE(tiling.ok());
  auto exact = compose(*set, *tiling, {32, 32, 32}, 8.0f);    // one voxel per texel
  auto scaled = compose(*set, *tiling, {80, 80, 80}, 20.0f);  // 2.5 voxels per texel
  ASSERT_TRUE(exact.ok() && scaled.ok());
  double worst = 0;
  for (int64_t z = 0; z < 80; z += 3)
    for (int64_t y = 0; y < 80; ++y)
      for (int64_t x = 0; x < 80; ++x) {
        const int64_t p[3] = {x, y, z};
        int i0[3];
        double w[3];
        for (int a = 0; a < 3; ++a) {
          const double t = std::clamp((double(p[a]) + 0.5) / 20.0 * 8.0 - 0.5, 0.0, 31.0);
          i0[a] = std::min(int(t), 30);
          w[a] = t - i0[a];
        }
        for (int k = 0; k < 3; ++k) {
          double ref = 0;
          for (int c = 0; c < 8; ++c) {
            double weight = 1;
            int64_t idx = 0, stride = 1;
            for (int a = 0; a < 3; ++a) {
              const int bit = (c >> a) & 1;
              weight *= bit ? w[a] : 1 - w[a];
              idx += (i0[a] + bit) * stride;
              stride *= 32;
            }
            ref += weight * exact->data[size_t(idx) * 3 + size_t(k)];
          }
          worst = std::max(worst, std::fabs(ref - scaled->data[size_t((z * 80 + y) * 80 + x) * 3 + size_t(k)]));
        }
      }
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace limner
