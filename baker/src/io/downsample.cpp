// A smaller level of a scan and its labels, for packs that must fit a browser's or a classroom
// machine's limits (limner-bake bake --max-dim): per-axis integer factors, block means for the
// scan, block majorities for the labels.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "limner/volume.h"

namespace limner {
namespace {

// The grid of blocks: dims ceil(d / f), spacing times f, and voxel i's centre at the centre of
// the old voxels i*f .. i*f + f - 1 (the affine's origin moves by (f - 1) / 2 old voxels).
VolumeGrid block_grid(const VolumeGrid& g, const std::array<int64_t, 3>& f) {
  VolumeGrid out = g;
  for (size_t a = 0; a < 3; ++a) {
    out.dims[a] = (g.dims[a] + f[a] - 1) / f[a];
    out.spacing[a] = g.spacing[a] * float(f[a]);
  }
  for (size_t r = 0; r < 3; ++r) {
    for (size_t a = 0; a < 3; ++a) {
      out.affine[r][3] += g.affine[r][a] * 0.5 * double(f[a] - 1);
      out.affine[r][a] = g.affine[r][a] * double(f[a]);
    }
  }
  return out;
}

// Calls fn(out_index, old indices of the block) for every block, z-slabs in parallel.
template <class Fn>
void for_each_block(const VolumeGrid& in, const VolumeGrid& out, const std::array<int64_t, 3>& f, Fn&& fn) {
  tbb::parallel_for(int64_t(0), out.dims[2], [&](int64_t z) {
    std::vector<int64_t> block;
    block.reserve(size_t(f[0] * f[1] * f[2]));
    for (int64_t y = 0; y < out.dims[1]; ++y)
      for (int64_t x = 0; x < out.dims[0]; ++x) {
        block.clear();
        for (int64_t k = z * f[2]; k < std::min(in.dims[2], (z + 1) * f[2]); ++k)
          for (int64_t j = y * f[1]; j < std::min(in.dims[1], (y + 1) * f[1]); ++j)
            for (int64_t i = x * f[0]; i < std::min(in.dims[0], (x + 1) * f[0]); ++i)
              block.push_back(in.index(i, j, k));
        fn(out.index(x, y, z), block);
      }
  });
}

bool integer_type(VoxelType t) { return t != VoxelType::f32 && t != VoxelType::f64 && t != VoxelType::rgb8; }

}  // namespace

std::array<int64_t, 3> downsample_factors(const VolumeGrid& grid, int64_t max_dim) {
  std::array<int64_t, 3> f{1, 1, 1};
  if (max_dim <= 0) return f;
  for (size_t a = 0; a < 3; ++a) f[a] = std::max<int64_t>(1, (grid.dims[a] + max_dim - 1) / max_dim);
  return f;
}

Volume downsample(const Volume& volume, const std::array<int64_t, 3>& factors) {
  Volume out;
  out.channels = volume.channels;
  out.stored_type = volume.stored_type;
  out.grid = block_grid(volume.grid, factors);
  const int64_t ch = volume.channels;
  out.data.resize(size_t(out.grid.voxel_count() * ch));
  // An integer scan stays integers (rounded means), so the pack still stores it as integers.
  const bool round = integer_type(volume.stored_type);
  for_each_block(volume.grid, out.grid, factors, [&](int64_t o, const std::vector<int64_t>& block) {
    for (int64_t c = 0; c < ch; ++c) {
      double sum = 0;
      for (int64_t v : block) sum += volume.data[size_t(v * ch + c)];
      const double mean = sum / double(block.size());
      out.data[size_t(o * ch + c)] = float(round ? std::nearbyint(mean) : mean);
    }
  });
  return out;
}

LabelVolume downsample_labels(const LabelVolume& labels, const std::array<int64_t, 3>& factors) {
  LabelVolume out;
  out.grid = block_grid(labels.grid, factors);
  out.labels.resize(size_t(out.grid.voxel_count()));
  for_each_block(labels.grid, out.grid, factors, [&](int64_t o, const std::vector<int64_t>& block) {
    thread_local std::vector<int32_t> values;
    values.clear();
    for (int64_t v : block) values.push_back(labels.labels[size_t(v)]);
    std::sort(values.begin(), values.end());
    int32_t best = values.front();
    size_t best_count = 0;
    for (size_t i = 0; i < values.size();) {  // the longest run; ties keep the smaller label
      size_t j = i;
      while (j < values.size() && values[j] == values[i]) ++j;
      if (j - i > best_count) best = values[i], best_count = j - i;
      i = j;
    }
    out.labels[size_t(o)] = best;
  });
  return out;
}

}  // namespace limner
