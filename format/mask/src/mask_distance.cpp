// Narrow-band signed distance of one object's voxels, the values of its MASK level set (mask_vdb.cpp).
// Exact Euclidean distance from each voxel centre to the object's surface, i.e. to the nearest voxel
// cube on the other side, as a separable min-plus transform with a window of the band's width per axis.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mask_internal.h"

namespace limner::mask {
namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();

struct Box3 {
  std::array<int64_t, 3> n{};
  int64_t index(int64_t x, int64_t y, int64_t z) const { return (z * n[1] + y) * n[0] + x; }
};

// cost[k]: squared distance from a voxel centre to the nearest face of the voxel k steps away on an
// axis of voxel size h (0 for k = 0); kFar past the window.
std::vector<float> offset_costs(float h, int window) {
  std::vector<float> c(size_t(window) + 2, kFar);
  c[0] = 0;
  for (int k = 1; k <= window; ++k) c[size_t(k)] = h * h * (float(k) - 0.5f) * (float(k) - 0.5f);
  return c;
}

template <class F>
void for_slices(int64_t count, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, count), [&](const tbb::blocked_range<int64_t>& r) {
    for (int64_t z = r.begin(); z < r.end(); ++z) f(z);
  });
}

// Along x: the cost of the nearest voxel whose membership is `feature`, in the same row.
void pass_x(const Box3& b, std::span<const uint8_t> member, uint8_t feature, const std::vector<float>& cost,
            std::vector<float>& out) {
  const int cap = int(cost.size()) - 1;
  for_slices(b.n[2], [&](int64_t z) {
    std::vector<int> steps(size_t(b.n[0]));
    for (int64_t y = 0; y < b.n[1]; ++y) {
      const int64_t row = b.index(0, y, z);
      int run = cap;
      for (int64_t x = 0; x < b.n[0]; ++x)
        steps[size_t(x)] = run = member[size_t(row + x)] == feature ? 0 : std::min(run + 1, cap);
      run = cap;
      for (int64_t x = b.n[0] - 1; x >= 0; --x) {
        run = member[size_t(row + x)] == feature ? 0 : std::min(run + 1, cap);
        out[size_t(row + x)] = cost[size_t(std::min(run, steps[size_t(x)]))];
      }
    }
  });
}

// out[i] = min over |k| <= window of cost[|k|] + in[i + k * stride], for lines of `length` elements.
void min_plus_line(const float* in, float* out, int64_t count, int64_t stride, int64_t at, int64_t length,
                   const std::vector<float>& cost) {
  std::copy(in, in + count, out);
  for (int64_t k = 1; k + 1 < int64_t(cost.size()); ++k) {
    const float c = cost[size_t(k)];
    if (at - k >= 0) {
      const float* p = in - k * stride;
      for (int64_t i = 0; i < count; ++i) out[i] = std::min(out[i], c + p[i]);
    }
    if (at + k < length) {
      const float* p = in + k * stride;
      for (int64_t i = 0; i < count; ++i) out[i] = std::min(out[i], c + p[i]);
    }
  }
}

// Squared distance from every voxel centre of the box to the nearest voxel cube whose membership is
// `feature`; exact wherever the nearest lies inside the window on every axis, else larger.
void squared_distance(const Box3& b, std::span<const uint8_t> member, uint8_t feature,
                      const std::array<std::vector<float>, 3>& cost, std::vector<float>& out, std::vector<float>& tmp) {
  pass_x(b, member, feature, cost[0], tmp);
  const int64_t nx = b.n[0], slice = b.n[0] * b.n[1];
  for_slices(b.n[2], [&](int64_t z) {
    for (int64_t y = 0; y < b.n[1]; ++y) {
      const int64_t i = b.index(0, y, z);
      min_plus_line(tmp.data() + i, out.data() + i, nx, nx, y, b.n[1], cost[1]);
    }
  });
  for_slices(b.n[2], [&](int64_t z) {
    const int64_t i = z * slice;
    min_plus_line(out.data() + i, tmp.data() + i, slice, slice, z, b.n[2], cost[2]);
  });
  out.swap(tmp);
}

}  // namespace

std::vector<VoxelBox> object_boxes(std::array<int64_t, 3> dims, std::span<const uint16_t> object_of_voxel,
                                   size_t count) {
  std::vector<VoxelBox> boxes(count);
  size_t v = 0;
  for (int64_t z = 0; z < dims[2]; ++z)
    for (int64_t y = 0; y < dims[1]; ++y)
      for (int64_t x = 0; x < dims[0]; ++x, ++v) {
        const uint16_t o = object_of_voxel[v];
        if (o == 0 || o > count) continue;
        VoxelBox& b = boxes[o - 1];
        const std::array<int64_t, 3> p{x, y, z};
        for (size_t a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], p[a]), b.hi[a] = std::max(b.hi[a], p[a]);
      }
  return boxes;
}

ObjectBand object_band(std::array<int64_t, 3> dims, std::span<const uint16_t> object_of_voxel, uint16_t id,
                       const VoxelBox& box, std::array<float, 3> spacing, float half_width) {
  ObjectBand band;
  std::array<std::vector<float>, 3> cost;
  for (size_t a = 0; a < 3; ++a) {
    // Offsets up to k with h (k - 1/2) < half_width can be nearer than the band's edge.
    const int window = int(std::ceil(half_width / spacing[a] + 0.5f));
    cost[a] = offset_costs(spacing[a], window);
    band.lo[a] = box.lo[a] - window;
    band.size[a] = box.hi[a] - box.lo[a] + 1 + 2 * window;
  }
  const Box3 b{band.size};
  const size_t n = size_t(band.size[0] * band.size[1] * band.size[2]);
  std::vector<uint8_t> member(n, 0);  // voxels beyond the volume are outside the object
  for_slices(b.n[2], [&](int64_t z) {
    const int64_t vz = band.lo[2] + z;
    if (vz < 0 || vz >= dims[2]) return;
    for (int64_t y = 0; y < b.n[1]; ++y) {
      const int64_t vy = band.lo[1] + y;
      if (vy < 0 || vy >= dims[1]) continue;
      for (int64_t x = std::max<int64_t>(0, -band.lo[0]); x < b.n[0] && band.lo[0] + x < dims[0]; ++x)
        member[size_t(b.index(x, y, z))] =
            object_of_voxel[size_t((vz * dims[1] + vy) * dims[0] + band.lo[0] + x)] == id;
    }
  });
  std::vector<float> inside(n), outside(n), tmp(n);
  squared_distance(b, member, 0, cost, inside, tmp);   // members: to the nearest non-member
  squared_distance(b, member, 1, cost, outside, tmp);  // the others: to the nearest member
  band.distance.swap(inside);
  for (size_t i = 0; i < n; ++i)
    band.distance[i] =
        member[i] ? -std::min(std::sqrt(band.distance[i]), half_width) : std::min(std::sqrt(outside[i]), half_width);
  return band;
}

}  // namespace limner::mask
