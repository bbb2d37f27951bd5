// Maximal-box search against brute force on random masks (the baseline of bench/sample_select).
#include <gtest/gtest.h>

#include <random>

#include "limner/pipeline.h"

namespace limner {
namespace {

// Largest box volume with sides >= min_side, by trying every box (prefix sums).
int64_t brute_force(const std::vector<uint8_t>& m, std::array<int64_t, 3> d, std::array<int64_t, 3> min_side) {
  const int64_t X = d[0], Y = d[1], Z = d[2];
  std::vector<int64_t> P(size_t((X + 1) * (Y + 1) * (Z + 1)), 0);
  auto at = [&](int64_t x, int64_t y, int64_t z) -> int64_t& { return P[size_t((z * (Y + 1) + y) * (X + 1) + x)]; };
  for (int64_t z = 1; z <= Z; ++z)
    for (int64_t y = 1; y <= Y; ++y)
      for (int64_t x = 1; x <= X; ++x)
        at(x, y, z) = int64_t(m[size_t(((z - 1) * Y + y - 1) * X + x - 1)] != 0) + at(x - 1, y, z) + at(x, y - 1, z) +
                      at(x, y, z - 1) - at(x - 1, y - 1, z) - at(x - 1, y, z - 1) - at(x, y - 1, z - 1) +
                      at(x - 1, y - 1, z - 1);
  int64_t best = 0;
  for (int64_t x0 = 0; x0 < X; ++x0)
    for (int64_t x1 = x0 + min_side[0]; x1 <= X; ++x1)
      for (int64_t y0 = 0; y0 < Y; ++y0)
        for (int64_t y1 = y0 + min_side[1]; y1 <= Y; ++y1)
          for (int64_t z0 = 0; z0 < Z; ++z0)
            for (int64_t z1 = z0 + min_side[2]; z1 <= Z; ++z1) {
              const int64_t vol = (x1 - x0) * (y1 - y0) * (z1 - z0);
              if (vol <= best) continue;
              const int64_t ones = at(x1, y1, z1) - at(x0, y1, z1) - at(x1, y0, z1) - at(x1, y1, z0) + at(x0, y0, z1) +
                                   at(x0, y1, z0) + at(x1, y0, z0) - at(x0, y0, z0);
              if (ones == vol) best = vol;
            }
  return best;
}

bool box_inside(const std::vector<uint8_t>& m, std::array<int64_t, 3> d, const Box& b) {
  for (int64_t z = b.origin[2]; z < b.origin[2] + b.size[2]; ++z)
    for (int64_t y = b.origin[1]; y < b.origin[1] + b.size[1]; ++y)
      for (int64_t x = b.origin[0]; x < b.origin[0] + b.size[0]; ++x)
        if (x >= d[0] || y >= d[1] || z >= d[2] || !m[size_t((z * d[1] + y) * d[0] + x)]) return false;
  return true;
}

TEST(MaxBox, MatchesBruteForceOnRandomMasks) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    std::array<int64_t, 3> d{int64_t(1 + rng() % 7), int64_t(1 + rng() % 6), int64_t(1 + rng() % 6)};
    const double density = 0.5 + 0.45 * double(rng() % 100) / 100.0;
    std::vector<uint8_t> m(size_t(d[0] * d[1] * d[2]));
    for (auto& v : m) v = uint8_t(double(rng() % 1000) / 1000.0 < density);
    std::array<int64_t, 3> min_side{int64_t(1 + rng() % 2), int64_t(1 + rng() % 2), int64_t(1 + rng() % 2)};
    const Box b = largest_box(MaskView{d, m}, min_side);
    const int64_t expect = brute_force(m, d, min_side);
    ASSERT_EQ(b.voxel_count(), expect) << "trial " << trial;
    if (expect > 0) {
      EXPECT_TRUE(box_inside(m, d, b)) << "trial " << trial;
      for (size_t a = 0; a < 3; ++a) EXPECT_GE(b.size[a], min_side[a]);
    }
    const auto near = near_largest_boxes(MaskView{d, m}, min_side, 0.8);
    if (expect > 0) {
      ASSERT_FALSE(near.empty());
      EXPECT_EQ(near.front().voxel_count(), expect);
      for (const Box& c : near) {
        EXPECT_TRUE(box_inside(m, d, c));
        EXPECT_GE(double(c.voxel_count()), 0.8 * double(expect));
      }
    } else {
      EXPECT_TRUE(near.empty());
    }
  }
}

TEST(MaxBox, FindsAPlantedBoxInASphere) {
  const int64_t n = 40;
  std::array<int64_t, 3> d{n, n, n};
  std::vector<uint8_t> m(size_t(n * n * n));
  for (int64_t z = 0; z < n; ++z)
    for (int64_t y = 0; y < n; ++y)
      for (int64_t x = 0; x < n; ++x) {
        const double r2 = double((x - 20) * (x - 20) + (y - 20) * (y - 20) + (z - 20) * (z - 20));
        m[size_t((z * n + y) * n + x)] = r2 <= 15.0 * 15.0;
      }
  const Box b = largest_box(MaskView{d, m}, {8, 8, 8});
  EXPECT_TRUE(box_inside(m, d, b));
  // The inscribed cube of a radius-15 ball has side ~17.3: volume >= 16^3.
  EXPECT_GE(b.voxel_count(), 16 * 16 * 16);
  EXPECT_EQ(largest_box(MaskView{d, m}, {32, 1, 1}).voxel_count(), 0);  // wider than the ball (diameter 31)
}

}  // namespace
}  // namespace limner
