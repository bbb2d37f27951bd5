#include <gtest/gtest.h>

#include <set>

#include "limner/pack_format.h"
#include "limner/tiling.h"

namespace limner {
namespace {

TEST(Tiling, ValidForManySeedsAndDims) {
  const std::array<uint32_t, 3> dims_list[] = {{1, 1, 1}, {1, 7, 1}, {3, 1, 5}, {5, 5, 5},
                                               {8, 8, 8}, {2, 9, 4}, {17, 3, 2}};
  for (const auto& dims : dims_list)
    for (uint64_t seed = 0; seed < 40; ++seed)
      for (uint32_t k : {2u, 3u}) {
        auto t = make_tiling(dims, k, seed);
        ASSERT_TRUE(t.ok()) << t.error().message;
        EXPECT_EQ(t->cells.size(), size_t(dims[0]) * dims[1] * dims[2]);
        const Status st = validate_tiling(*t);
        EXPECT_TRUE(st.ok()) << st.error().message;
      }
}

TEST(Tiling, ValidatorCatchesMismatch) {
  auto t = make_tiling({4, 4, 4}, 2, 3);
  ASSERT_TRUE(t.ok());
  Tiling bad = *t;
  // Flip the j choice of a cell: its +faces change on every axis, so the next cell mismatches.
  bad.cells[bad.index(1, 1, 1)] ^= 1;
  EXPECT_FALSE(validate_tiling(bad).ok());
  bad = *t;
  bad.cells[0] = 16;
  const Status st = validate_tiling(bad);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("(0,0,0)"), std::string::npos);
}

TEST(Tiling, ZeroDimIsAnError) {
  EXPECT_FALSE(make_tiling({0, 4, 4}, 2, 1).ok());
  EXPECT_FALSE(make_tiling({4, 4, 0}, 2, 1).ok());
  EXPECT_FALSE(make_tiling({4, 4, 4}, 1, 1).ok());
}

TEST(Tiling, LargeTilingUsesAll16Cubes) {
  auto t = make_tiling({16, 16, 16}, 2, 11);
  ASSERT_TRUE(t.ok());
  std::set<uint16_t> used(t->cells.begin(), t->cells.end());
  EXPECT_EQ(used.size(), 16u);
  auto t3 = make_tiling({16, 16, 16}, 3, 11);
  ASSERT_TRUE(t3.ok());
  EXPECT_EQ(std::set<uint16_t>(t3->cells.begin(), t3->cells.end()).size(), 81u);
}

TEST(Tiling, NoShorterPeriodOnAnyAxis) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    auto t = make_tiling({12, 10, 9}, 2, seed);
    ASSERT_TRUE(t.ok());
    for (int axis = 0; axis < 3; ++axis)
      for (uint32_t p = 1; p < t->dims[size_t(axis)]; ++p)
        EXPECT_FALSE(tiling_has_period(*t, axis, p)) << axis << " " << p;
  }
}

TEST(Tiling, PeriodDetectorFindsAPeriod) {
  // A hand-made periodic layout (valid or not) must be detected, else the test above proves nothing.
  Tiling t;
  t.dims = {6, 2, 2};
  t.cells.resize(t.cell_count());
  for (uint32_t z = 0; z < 2; ++z)
    for (uint32_t y = 0; y < 2; ++y)
      for (uint32_t x = 0; x < 6; ++x) t.cells[t.index(x, y, z)] = uint16_t((x % 3) + 4 * y);
  EXPECT_TRUE(tiling_has_period(t, 0, 3));
  EXPECT_FALSE(tiling_has_period(t, 0, 2));
}

TEST(Tiling, Deterministic) {
  auto a = make_tiling({9, 8, 7}, 2, 42), b = make_tiling({9, 8, 7}, 2, 42), c = make_tiling({9, 8, 7}, 2, 43);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->cells, b->cells);
  EXPECT_NE(a->cells, c->cells);
  // Pinned values: the PRNG is ours, so the tiling must not change across platforms or releases.
  SplitMix64 g(0);
  EXPECT_EQ(g.next(), 0xE220A8397B1DCDAFull);
}

}  // namespace
}  // namespace limner
