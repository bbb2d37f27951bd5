// merge_bricks: the pack's bricks merged k x k x k are exactly the bricks the baker would write
// for the brick size kB (SPEC.md BRCK), so `brick_size` may ask for any multiple.
#include <gtest/gtest.h>

#include <cstring>

#include "limner/pack_gpu.h"
#include "precompute.h"

namespace limner::rt {
namespace {

TEST(Bricks, MergedBricksEqualTheBricksOfTheLargerSize) {
  const std::array<uint32_t, 3> dims{37, 21, 18};  // not multiples of any brick size: clamped edges
  const size_t voxels = size_t(dims[0]) * dims[1] * dims[2];
  std::vector<uint16_t> norm(voxels);
  std::vector<uint8_t> labels(norm.size());
  uint32_t h = 12345;
  for (size_t i = 0; i < norm.size(); ++i) {
    h = h * 1664525u + 1013904223u;
    norm[i] = uint16_t(h >> 16);
    labels[i] = uint8_t((h >> 8) % 5 == 0 ? (h >> 3) % 4 : 0);
  }
  const BrickGrid fine = compute_bricks(norm, labels, dims, 2);
  for (uint32_t factor : {2u, 3u, 4u}) {
    const BrickGrid merged = merge_bricks(fine, dims, factor);
    const BrickGrid direct = compute_bricks(norm, labels, dims, 2 * factor);
    ASSERT_EQ(merged.dims, direct.dims) << "factor " << factor;
    ASSERT_EQ(merged.count(), direct.count());
    for (size_t i = 0; i < direct.count(); ++i) {
      EXPECT_EQ(merged.ranges[i].value_min, direct.ranges[i].value_min) << "brick " << i << " factor " << factor;
      EXPECT_EQ(merged.ranges[i].value_max, direct.ranges[i].value_max) << "brick " << i << " factor " << factor;
    }
    EXPECT_EQ(merged.offsets, direct.offsets) << "factor " << factor;
    EXPECT_EQ(merged.objects, direct.objects) << "factor " << factor;
  }
}

}  // namespace
}  // namespace limner::rt
