// Exact maximal axis-aligned box inside a 3D mask.
// For every z-extent [z0, z1] the boxes with exactly that extent are the rectangles of the slab's
// AND-projection; the largest is found by the histogram/stack method (every maximal rectangle is
// seen at its bottom row with its lowest bar), so the side minima are a plain filter.
#include <algorithm>

#include "limner/sample_select.h"

namespace limner {
namespace {

struct Rect {
  int64_t x = 0, y = 0, w = 0, h = 0;
  int64_t area() const { return w * h; }
};

// Largest rectangle of ones in a w x h matrix with sides >= (mw, mh).
Rect largest_rect(const std::vector<uint8_t>& m, int64_t w, int64_t h, int64_t mw, int64_t mh,
                  std::vector<int64_t>& heights, std::vector<int64_t>& stack) {
  Rect best;
  heights.assign(size_t(w) + 1, 0);
  for (int64_t y = 0; y < h; ++y) {
    const uint8_t* row = m.data() + y * w;
    for (int64_t x = 0; x < w; ++x) heights[size_t(x)] = row[x] ? heights[size_t(x)] + 1 : 0;
    heights[size_t(w)] = 0;  // sentinel
    stack.clear();
    for (int64_t x = 0; x <= w; ++x) {
      while (!stack.empty() && heights[size_t(stack.back())] >= heights[size_t(x)]) {
        const int64_t bar = heights[size_t(stack.back())];
        stack.pop_back();
        const int64_t left = stack.empty() ? 0 : stack.back() + 1;
        const int64_t width = x - left;
        if (bar >= mh && width >= mw && bar * width > best.area()) best = Rect{left, y - bar + 1, width, bar};
      }
      stack.push_back(x);
    }
  }
  return best;
}

// Bounding box of the ones; size 0 when empty.
Box bounding_box(const MaskView& mask) {
  const auto [X, Y, Z] = mask.dims;
  int64_t lo[3] = {X, Y, Z}, hi[3] = {-1, -1, -1};
  for (int64_t z = 0; z < Z; ++z)
    for (int64_t y = 0; y < Y; ++y) {
      const uint8_t* row = mask.inside.data() + (z * Y + y) * X;
      for (int64_t x = 0; x < X; ++x)
        if (row[x]) {
          lo[0] = std::min(lo[0], x), hi[0] = std::max(hi[0], x);
          lo[1] = std::min(lo[1], y), hi[1] = std::max(hi[1], y);
          lo[2] = std::min(lo[2], z), hi[2] = std::max(hi[2], z);
        }
    }
  Box b;
  if (hi[0] < 0) return b;
  for (int a = 0; a < 3; ++a) b.origin[size_t(a)] = lo[a], b.size[size_t(a)] = hi[a] - lo[a] + 1;
  return b;
}

// Best box of every slab whose volume can reach `fraction` of the best so far.
std::vector<Box> slab_boxes(const MaskView& mask, std::array<int64_t, 3> min_side, double fraction) {
  std::vector<Box> out;
  if (mask.dims[0] <= 0 || mask.dims[1] <= 0 || mask.dims[2] <= 0) return out;
  if (mask.inside.size() < size_t(mask.dims[0] * mask.dims[1] * mask.dims[2])) return out;
  const Box bb = bounding_box(mask);
  if (bb.voxel_count() == 0) return out;
  const int64_t W = bb.size[0], H = bb.size[1], D = bb.size[2];
  const int64_t mx = std::max<int64_t>(1, min_side[0]), my = std::max<int64_t>(1, min_side[1]),
                mz = std::max<int64_t>(1, min_side[2]);
  if (W < mx || H < my || D < mz) return out;
  std::vector<uint8_t> proj(size_t(W * H));
  std::vector<int64_t> heights, stack;
  int64_t best = 0;
  for (int64_t z0 = 0; z0 + mz <= D; ++z0) {
    std::fill(proj.begin(), proj.end(), uint8_t(1));
    for (int64_t z1 = z0; z1 < D; ++z1) {
      int64_t ones = 0;
      for (int64_t y = 0; y < H; ++y) {
        const uint8_t* src =
            mask.inside.data() + ((bb.origin[2] + z1) * mask.dims[1] + bb.origin[1] + y) * mask.dims[0] + bb.origin[0];
        uint8_t* dst = proj.data() + y * W;
        for (int64_t x = 0; x < W; ++x) {
          dst[x] = uint8_t(dst[x] & (src[x] != 0));
          ones += dst[x];
        }
      }
      // No deeper slab from z0 can beat `fraction` of the best: the area only shrinks.
      if (double(ones) * double(D - z0) < fraction * double(best) || ones < mx * my) break;
      const int64_t t = z1 - z0 + 1;
      if (t < mz) continue;
      const Rect r = largest_rect(proj, W, H, mx, my, heights, stack);
      if (r.area() == 0) break;
      const int64_t vol = r.area() * t;
      if (double(vol) >= fraction * double(best)) {
        Box b;
        b.origin = {bb.origin[0] + r.x, bb.origin[1] + r.y, bb.origin[2] + z0};
        b.size = {r.w, r.h, t};
        out.push_back(b);
        best = std::max(best, vol);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Box& a, const Box& b) { return a.voxel_count() > b.voxel_count(); });
  return out;
}

}  // namespace

Box largest_box(const MaskView& mask, std::array<int64_t, 3> min_side) {
  auto boxes = slab_boxes(mask, min_side, 1.0);
  return boxes.empty() ? Box{} : boxes.front();
}

std::vector<Box> near_largest_boxes(const MaskView& mask, std::array<int64_t, 3> min_side, double min_fraction,
                                    size_t max_count) {
  min_fraction = std::clamp(min_fraction, 0.0, 1.0);
  auto boxes = slab_boxes(mask, min_side, min_fraction);
  if (boxes.empty()) return boxes;
  const double cut = min_fraction * double(boxes.front().voxel_count());
  std::vector<Box> out;
  for (const Box& b : boxes)
    if (double(b.voxel_count()) >= cut && out.size() < max_count) out.push_back(b);
  return out;
}

}  // namespace limner
