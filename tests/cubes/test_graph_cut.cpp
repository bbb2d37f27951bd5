#include <gtest/gtest.h>

#include "limner/cubes.h"
#include "synthetic.h"

namespace limner {
namespace {

std::vector<uint8_t> ends_constrained(std::array<int, 3> d) {
  std::vector<uint8_t> c(static_cast<size_t>(d[0]) * d[1] * d[2], kCutFree);
  for (int z = 0; z < d[2]; ++z)
    for (int y = 0; y < d[1]; ++y) {
      c[size_t((z * d[1] + y) * d[0])] = kCutKeepA;
      c[size_t((z * d[1] + y) * d[0] + d[0] - 1)] = kCutTakeB;
    }
  return c;
}

TEST(GraphCut, IdenticalOverlapsCostNothing) {
  const Volume v = test::smooth_field(12, 3, 5);
  const std::array<int, 3> d{12, 12, 12};
  const CutResult r = graph_cut(v.data, v.data, d, 3, ends_constrained(d), false);
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_EQ(r.take_b[0], 0);
  EXPECT_EQ(r.take_b[11], 1);
}

TEST(GraphCut, CutRunsWhereCostIsLeast) {
  // A is 0 everywhere, B is 1 except the plane x = 10: the only cheap place to switch.
  const std::array<int, 3> d{16, 4, 4};
  const size_t n = 16 * 4 * 4;
  std::vector<float> a(n, 0.0f), b(n, 1.0f);
  for (size_t v = 0; v < n; ++v)
    if (v % 16 == 10) b[v] = 0.0f;
  for (bool normalised : {false, true}) {
    const CutResult r = graph_cut(a, b, d, 1, ends_constrained(d), normalised);
    for (int row = 0; row < 16; ++row) {
      int first_b = -1;
      for (int x = 0; x < 16; ++x)
        if (r.take_b[size_t(row * 16 + x)]) {
          first_b = x;
          break;
        }
      EXPECT_TRUE(first_b == 10 || first_b == 11) << "row " << row << " switches at " << first_b;
      for (int x = first_b; x < 16; ++x) EXPECT_EQ(r.take_b[size_t(row * 16 + x)], 1);  // one switch per row
    }
    EXPECT_NEAR(r.cost, 16.0, 1e-9);  // 16 rows, cost 1 each
    EXPECT_EQ(r.seam_pairs, 16);
  }
}

TEST(GraphCut, ResultIsAValidMixRespectingConstraints) {
  const Volume va = test::smooth_field(10, 3, 1), vb = test::smooth_field(10, 3, 2);
  const std::array<int, 3> d{10, 10, 10};
  std::vector<uint8_t> c(1000, kCutFree);
  SplitMix64 g(9);
  for (auto& k : c) {
    const uint64_t r = g.below(10);
    k = r == 0 ? kCutKeepA : r == 1 ? kCutTakeB : kCutFree;
  }
  const CutResult r = graph_cut(va.data, vb.data, d, 3, c, false);
  ASSERT_EQ(r.take_b.size(), 1000u);
  // The Kwatra cost of a labelling: every neighbour pair whose sources differ.
  auto kwatra = [&](const std::vector<uint8_t>& take_b, int64_t* pairs = nullptr) {
    double cost = 0;
    for (int z = 0; z < 10; ++z)
      for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
          const size_t s = size_t((z * 10 + y) * 10 + x);
          const size_t nb[3] = {s + 1, s + 10, s + 100};
          const bool ok[3] = {x + 1 < 10, y + 1 < 10, z + 1 < 10};
          for (int a = 0; a < 3; ++a) {
            if (!ok[a] || take_b[s] == take_b[nb[a]]) continue;
            for (int k = 0; k < 3; ++k)
              cost += std::fabs(va.data[s * 3 + k] - vb.data[s * 3 + k]) +
                      std::fabs(va.data[nb[a] * 3 + k] - vb.data[nb[a] * 3 + k]);
            if (pairs) ++*pairs;
          }
        }
    return cost;
  };
  int free_from_a = 0, free_from_b = 0;
  for (size_t v = 0; v < 1000; ++v) {
    ASSERT_TRUE(r.take_b[v] == 0 || r.take_b[v] == 1) << "voxel " << v << " is " << int(r.take_b[v]);
    if (c[v] == kCutKeepA) {
      EXPECT_EQ(r.take_b[v], 0);
    }
    if (c[v] == kCutTakeB) {
      EXPECT_EQ(r.take_b[v], 1);
    }
    if (c[v] == kCutFree) (r.take_b[v] ? free_from_b : free_from_a)++;
  }
  // Constraints of both kinds are scattered everywhere: a real mix uses both sources for free voxels.
  EXPECT_GT(free_from_a, 0);
  EXPECT_GT(free_from_b, 0);
  // The reported cost is the Kwatra cost of exactly the pairs whose sources differ.
  int64_t pairs = 0;
  const double cost = kwatra(r.take_b, &pairs);
  EXPECT_NEAR(r.cost, cost, 1e-6 * (1 + cost));
  EXPECT_EQ(r.seam_pairs, pairs);
  // A minimum cut: moving any one free voxel to the other source never lowers the cost.
  std::vector<uint8_t> flipped = r.take_b;
  for (size_t v = 0; v < 1000; ++v) {
    if (c[v] != kCutFree) continue;
    flipped[v] ^= 1;
    EXPECT_GE(kwatra(flipped), cost - 1e-9 * (1 + cost)) << "flipping voxel " << v;
    flipped[v] ^= 1;
  }
  // A min cut is no worse than the trivial labelling (constraints plus "free = A").
  std::vector<uint8_t> trivial(1000);
  for (size_t v = 0; v < 1000; ++v) trivial[v] = c[v] == kCutTakeB ? kCutTakeB : kCutKeepA;
  const CutResult t = graph_cut(va.data, vb.data, d, 3, trivial, false);
  EXPECT_LE(r.cost, t.cost + 1e-9);
}

}  // namespace
}  // namespace limner
