#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdio>

#include "limner/cubes.h"
#include "synthetic.h"

namespace limner {
namespace {

SeamRatios seams_of(const CubeSet& set, uint64_t seed, int cells = 6) {
  auto tiling = make_tiling({uint32_t(cells), uint32_t(cells), uint32_t(cells)}, uint32_t(set.colours), seed);
  EXPECT_TRUE(tiling.ok());
  const int64_t n = int64_t(cells) * set.cube_size;
  auto tex = compose(set, *tiling, {n, n, n}, float(set.cube_size));
  EXPECT_TRUE(tex.ok());
  return measure_seams(*tex, set.cube_size);
}

TEST(Synthesis, SmoothFieldSeamsNearOneWithEdgeVolumesWorseWithout) {
  const Volume sample = test::smooth_field(48, 3, 3);
  CubeSynthesisOptions o;
  o.cube_size = 12;
  o.seed = 5;
  SeamRatios r[3];
  const EdgeMode modes[3] = {EdgeMode::volumes, EdgeMode::factor, EdgeMode::none};
  for (int m = 0; m < 3; ++m) {
    o.edges = modes[m];
    CubeReport rep;
    auto set = synthesize_cubes(sample, o, &rep);
    ASSERT_TRUE(set.ok()) << set.error().message;
    r[m] = seams_of(*set, 9);
    std::printf("%-8s face %.3f edge %.3f  cut error %.3f edge error %.3f  %.3f s\n", edge_mode_name(modes[m]),
                r[m].face, r[m].edge, rep.cut_error, rep.edge_error, rep.seconds_total);
  }
  auto naive = naive_cubes(sample, 12, 2, 5);
  ASSERT_TRUE(naive.ok());
  const SeamRatios rn = seams_of(*naive, 9);
  std::printf("naive    face %.3f edge %.3f\n", rn.face, rn.edge);
  EXPECT_LT(r[0].face, 1.15);
  EXPECT_LT(r[0].edge, 1.15);
  EXPECT_GT(r[2].edge, r[0].edge * 1.5);
  EXPECT_GT(rn.face, r[0].face * 2.0);
}

TEST(Synthesis, ScalarSampleWorks) {
  const Volume sample = test::smooth_field(40, 1, 8);
  CubeSynthesisOptions o;
  o.cube_size = 8;
  auto set = synthesize_cubes(sample, o);
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_EQ(set->channels, 1);
  EXPECT_EQ(set->texels.size(), 16u * 8 * 8 * 8);
  const SeamRatios r = seams_of(*set, 2);
  EXPECT_LT(r.face, 1.2);
}

TEST(Synthesis, DeterministicForASeedWhateverTheThreads) {
  const Volume sample = test::smooth_field(32, 3, 4);
  CubeSynthesisOptions o;
  o.cube_size = 8;
  o.seed = 77;
  o.sharpen = 0.5f;
  auto a = synthesize_cubes(sample, o);
  std::vector<float> b_texels;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    auto b = synthesize_cubes(sample, o);
    ASSERT_TRUE(b.ok());
    b_texels = b->texels;
  }
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->texels, b_texels);
  o.seed = 78;
  auto c = synthesize_cubes(sample, o);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->texels, c->texels);
  o.edges = EdgeMode::factor;
  auto f1 = synthesize_cubes(sample, o), f2 = synthesize_cubes(sample, o);
  ASSERT_TRUE(f1.ok() && f2.ok());
  EXPECT_EQ(f1->texels, f2->texels);
}

TEST(Synthesis, BadInputIsAnError) {
  const Volume sample = test::smooth_field(20, 3, 4);
  CubeSynthesisOptions o;
  o.cube_size = 3;
  EXPECT_FALSE(synthesize_cubes(sample, o).ok());
  o.cube_size = 11;  // 2 * 11 > 20
  auto r = synthesize_cubes(sample, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("two cubes"), std::string::npos);
  o.cube_size = 8;
  Volume two = sample;
  two.channels = 2;
  EXPECT_FALSE(synthesize_cubes(two, o).ok());
  EXPECT_TRUE(synthesize_cubes(sample, o).ok());
  EXPECT_FALSE(parse_edge_mode("sometimes").ok());
  EXPECT_EQ(*parse_edge_mode("factor"), EdgeMode::factor);
}

TEST(Synthesis, SharpenKeepsEachCubeMean) {
  const Volume sample = test::smooth_field(32, 1, 4, 1.2);
  auto set = naive_cubes(sample, 8, 2, 3);
  ASSERT_TRUE(set.ok());
  CubeSet sharp = *set;
  sharpen_cubes(sharp, 1.0f);
  double var_before = 0, var_after = 0;
  for (int i = 0; i < 16; ++i) {
    double m0 = 0, m1 = 0;
    for (size_t v = 0; v < 512; ++v) {
      m0 += set->cube(i)[v];
      m1 += sharp.cube(i)[v];
    }
    EXPECT_NEAR(m0 / 512, m1 / 512, 1e-4);
    for (size_t v = 0; v + 1 < 512; ++v) {
      if (v % 8 == 7) continue;  // x neighbours only
      var_before += std::fabs(set->cube(i)[v + 1] - set->cube(i)[v]);
      var_after += std::fabs(sharp.cube(i)[v + 1] - sharp.cube(i)[v]);
    }
  }
  EXPECT_GT(var_after, var_before * 1.2);  // more local contrast
}

TEST(Synthesis, BaseBlocksAreDistinct) {
  const Volume sample = test::smooth_field(64, 1, 21);
  CubeSynthesisOptions o;
  o.cube_size = 8;
  CubeReport rep;
  auto set = synthesize_cubes(sample, o, &rep);
  ASSERT_TRUE(set.ok()) << set.error().message;
  ASSERT_EQ(rep.base_block_origins.size(), 16u);
  // 64^3 holds 512 disjoint 8^3 blocks: no two cubes may share any voxel of their base blocks.
  EXPECT_EQ(rep.base_overlap_max, 0.0);
  for (size_t i = 0; i < 16; ++i)
    for (size_t j = 0; j < i; ++j) EXPECT_NE(rep.base_block_origins[i], rep.base_block_origins[j]);
}

// The invariant that makes every face plane seamless (and lets an atlas keep gutters): every cube
// whose -x face has colour c starts with the same layer, the one every cube whose +x face has
// colour c ends next to; likewise for y and z. The voxels along cube edges are one edge volume's.
TEST(Synthesis, FaceLayersAreSharedByColourAndEdgesByAll) {
  const Volume sample = test::smooth_field(48, 3, 6);
  CubeSynthesisOptions o;
  o.cube_size = 8;
  auto set = synthesize_cubes(sample, o);
  ASSERT_TRUE(set.ok()) << set.error().message;
  const int C = 8;
  auto texel = [&](int cube, int x, int y, int z, int k) {
    return set->cube(cube)[size_t((z * C + y) * C + x) * 3 + size_t(k)];
  };
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      const pack::CubeFaces fi = pack::cube_faces(uint32_t(i), 2), fj = pack::cube_faces(uint32_t(j), 2);
      for (int u = 0; u < C; ++u)
        for (int w = 0; w < C; ++w)
          for (int k = 0; k < 3; ++k) {
            if (fi.neg_x == fj.neg_x) {
              ASSERT_EQ(texel(i, 0, u, w, k), texel(j, 0, u, w, k));
            }
            if (fi.pos_y == fj.pos_y) {
              ASSERT_EQ(texel(i, u, C - 1, w, k), texel(j, u, C - 1, w, k));
            }
            if (fi.neg_z == fj.neg_z) {
              ASSERT_EQ(texel(i, u, w, 0, k), texel(j, u, w, 0, k));
            }
          }
      for (int w = 0; w < C; ++w)
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(texel(i, 0, 0, w, k), texel(j, 0, 0, w, k));                  // a z edge
          ASSERT_EQ(texel(i, w, C - 1, C - 1, k), texel(j, w, C - 1, C - 1, k));  // an x edge
        }
    }
}

TEST(Synthesis, ProbeFindsAPlantedSeamAndAPeriod) {
  // One cube repeated: autocorrelation 1 at lags C and 2C. Random blocks: far lower.
  const Volume sample = test::smooth_field(64, 1, 4, 0.8);
  auto naive = naive_cubes(sample, 8, 2, 1);
  ASSERT_TRUE(naive.ok());
  CubeSet same = *naive;
  for (int i = 1; i < 16; ++i) std::copy(same.cube(0), same.cube(0) + 512, same.cube(i));
  auto tiling = make_tiling({6, 6, 6}, 2, 3);
  ASSERT_TRUE(tiling.ok());
  auto periodic = compose(same, *tiling, {48, 48, 48}, 8.0f);
  auto random = compose(*naive, *tiling, {48, 48, 48}, 8.0f);
  ASSERT_TRUE(periodic.ok() && random.ok());
  EXPECT_GT(probe_texture(*periodic, 8).autocorrelation_c, 0.99);
  EXPECT_GT(interior_correlation(same), 0.99);
  EXPECT_LT(probe_texture(*random, 8).autocorrelation_c, 0.5);
  EXPECT_LT(interior_correlation(*naive), 0.5);
  // A step planted at offset 3 of every cube along x shows at offset 3 and nowhere else.
  Volume stepped = crop(sample, Box{{0, 0, 0}, {48, 48, 48}});  // natural: no seams anywhere
  for (int64_t z = 0; z < 48; ++z)
    for (int64_t y = 0; y < 48; ++y)
      for (int64_t x = 0; x < 48; ++x)
        if (x % 8 >= 3) stepped.data[size_t((z * 48 + y) * 48 + x)] += 0.5f * float((x / 8) % 2);
  const TextureProbe p = probe_texture(stepped, 8);
  EXPECT_GT(p.face[3], 2.0);
  EXPECT_EQ(p.worst_face, p.face[3]);
  EXPECT_LT(p.face[5], 1.5);
}

}  // namespace
}  // namespace limner
