// Composition of textures from a cube set and a tiling (gather), and the seam ratio metric.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string>

#include "cubes/text.h"
#include "limner/cubes.h"

namespace limner {

Result<Tiling> tiling_for(std::array<int64_t, 3> size, float scale, uint32_t colours, uint64_t seed) {
  if (!(scale > 0.0f) || !std::isfinite(scale))
    return make_error(Errc::invalid_argument, "render scale must be positive, got " + std::to_string(scale));
  std::array<uint32_t, 3> dims{};
  for (size_t a = 0; a < 3; ++a) {
    if (size[a] <= 0)
      return make_error(Errc::invalid_argument, "texture size must be positive on every axis, got " +
                                                    std::to_string(size[0]) + "," + std::to_string(size[1]) + "," +
                                                    std::to_string(size[2]));
    const double cells = std::ceil(double(size[a]) / double(scale));
    if (cells > 65535.0) return make_error(Errc::invalid_argument, "texture needs more than 65535 cubes on an axis");
    dims[a] = uint32_t(cells);
  }
  return make_tiling(dims, colours, seed);
}

Result<Volume> compose(const CubeSet& set, const Tiling& tiling, std::array<int64_t, 3> size, float scale) {
  Volume out;
  if (Status st = compose_into(set, tiling, size, scale, out); !st) return std::move(st).error();
  return out;
}

Status compose_into(const CubeSet& set, const Tiling& tiling, std::array<int64_t, 3> size, float scale, Volume& out) {
  if (!(scale > 0.0f) || !std::isfinite(scale))
    return make_error(Errc::invalid_argument, "render scale must be positive, got " + std::to_string(scale));
  const int C = set.cube_size, ch = set.channels;
  if (C <= 0 || (ch != 1 && ch != 3) || set.texels.size() != set.cube_voxels() * size_t(ch) * size_t(set.cube_count()))
    return make_error(Errc::invalid_argument, "cube set is empty or inconsistent");
  if (tiling.colours != uint32_t(set.colours))
    return make_error(Errc::invalid_argument, "tiling has " + std::to_string(tiling.colours) +
                                                  " colours per axis, cube set " + std::to_string(set.colours));
  if (tiling.cells.size() != tiling.cell_count()) return make_error(Errc::invalid_argument, "tiling is inconsistent");
  for (size_t a = 0; a < 3; ++a) {
    if (size[a] <= 0) return make_error(Errc::invalid_argument, "texture size must be positive on every axis");
    const double need = std::ceil(double(size[a]) / double(scale));
    if (need > double(tiling.dims[a]))
      return make_error(Errc::invalid_argument, "tiling has " + std::to_string(tiling.dims[a]) + " cells on axis " +
                                                    std::to_string(a) + ", the texture needs " +
                                                    std::to_string(int64_t(need)));
  }
  const uint32_t ncubes = uint32_t(set.cube_count());
  for (uint16_t c : tiling.cells)
    if (c >= ncubes) return make_error(Errc::invalid_argument, "tiling refers to cube " + std::to_string(c));

  out.grid = VolumeGrid{};
  out.grid.dims = size;
  out.channels = ch;
  out.stored_type = ch == 3 ? VoxelType::rgb8 : VoxelType::f32;
  const size_t count = size_t(size[0]) * size_t(size[1]) * size_t(size[2]) * size_t(ch);
  if (count > (size_t(1) << 32))
    return make_error(Errc::out_of_memory, text::cat("texture of ", count, " values is over the limit of 2^32"));
  try {
    if (out.data.size() != count) out.data.resize(count);  // every voxel is written below
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory, text::cat("texture of ", count, " values does not fit in memory"));
  }
  const int64_t X = size[0], Y = size[1];
  const size_t cv = set.cube_voxels();
  const bool exact = double(scale) == double(C);

  // Per axis and coordinate: cell, the two texels and the weight (voxel centres at +0.5).
  struct Axis {
    uint32_t cell;
    int i0, i1;
    float f;
  };
  std::array<std::vector<Axis>, 3> axes;
  if (!exact)
    for (size_t a = 0; a < 3; ++a) {
      axes[a].resize(size_t(size[a]));
      for (int64_t p = 0; p < size[a]; ++p) {
        const double q = (double(p) + 0.5) / double(scale);
        Axis& e = axes[a][size_t(p)];
        e.cell = uint32_t(std::floor(q));
        // Across a cube face the texel on the other side is the neighbour's (gutter_source), as
        // the runtime reads it from the atlas gutter; only the texture's own border clamps.
        const bool first = e.cell == 0, last = double(e.cell + 1) * scale >= double(size[a]);
        const double u = std::clamp((q - e.cell) * C - 0.5, first ? 0.0 : -1.0, last ? double(C - 1) : double(C));
        e.i0 = int(std::floor(u));
        e.i1 = std::min(e.i0 + 1, last ? C - 1 : C);
        e.f = float(u - e.i0);
      }
    }
  const GutterTable beyond(C, set.colours);  // the neighbours' texels across faces, edges, corners
  tbb::parallel_for(int64_t(0), size[2], [&](int64_t z) {
    for (int64_t y = 0; y < Y; ++y) {
      float* row = out.data.data() + size_t((z * Y + y) * X) * ch;
      if (exact) {
        const uint32_t cz = uint32_t(z / C), cy = uint32_t(y / C);
        const int lz = int(z % C), ly = int(y % C);
        for (int64_t x = 0; x < X;) {
          const uint32_t cx = uint32_t(x / C);
          const int lx = int(x % C);
          const int64_t run = std::min<int64_t>(C - lx, X - x);
          const float* src =
              set.texels.data() + (size_t(tiling.at(cx, cy, cz)) * cv + size_t((lz * C + ly) * C + lx)) * ch;
          std::memcpy(row + size_t(x) * ch, src, size_t(run) * ch * sizeof(float));
          x += run;
        }
        continue;
      }
      // Scaled: trilinear over the tiled texture, x lookups precomputed per texture; corners
      // outside the cell's cube come from its neighbours (gutter_source).
      const Axis& ay = axes[1][size_t(y)];
      const Axis& az = axes[2][size_t(z)];
      for (int64_t x = 0; x < X; ++x) {
        const Axis& ax = axes[0][size_t(x)];
        const int cube = tiling.at(ax.cell, ay.cell, az.cell);
        auto texel = [&](int tx, int ty, int tz) {
          if (tx >= 0 && ty >= 0 && tz >= 0 && tx < C && ty < C && tz < C)
            return set.cube(cube) + size_t((tz * C + ty) * C + tx) * ch;
          const TexelSource src = beyond(cube, {tx, ty, tz});
          return set.cube(src.cube) + size_t((src.texel[2] * C + src.texel[1]) * C + src.texel[0]) * ch;
        };
        const float* c000 = texel(ax.i0, ay.i0, az.i0);
        const float* c100 = texel(ax.i1, ay.i0, az.i0);
        const float* c010 = texel(ax.i0, ay.i1, az.i0);
        const float* c110 = texel(ax.i1, ay.i1, az.i0);
        const float* c001 = texel(ax.i0, ay.i0, az.i1);
        const float* c101 = texel(ax.i1, ay.i0, az.i1);
        const float* c011 = texel(ax.i0, ay.i1, az.i1);
        const float* c111 = texel(ax.i1, ay.i1, az.i1);
        const float fx = ax.f, fy = ay.f, fz = az.f;
        for (int k = 0; k < ch; ++k) {
          const float a0 = c000[k] + (c100[k] - c000[k]) * fx, a1 = c010[k] + (c110[k] - c010[k]) * fx;
          const float b0 = c001[k] + (c101[k] - c001[k]) * fx, b1 = c011[k] + (c111[k] - c011[k]) * fx;
          const float p0 = a0 + (a1 - a0) * fy, p1 = b0 + (b1 - b0) * fy;
          row[size_t(x) * ch + k] = p0 + (p1 - p0) * fz;
        }
      }
    }
  });
  return {};
}

SeamRatios measure_seams(const Volume& v, int cv) {
  SeamRatios r;
  const int64_t X = v.grid.dims[0], Y = v.grid.dims[1], Z = v.grid.dims[2];
  const int ch = v.channels;
  if (cv <= 0 || X <= 0 || Y <= 0 || Z <= 0 || v.data.size() < size_t(X * Y * Z) * size_t(ch)) return r;
  struct Acc {
    double sum[3] = {0, 0, 0};  // inside, face, edge
    int64_t n[3] = {0, 0, 0};
  };
  std::vector<Acc> per_z(static_cast<size_t>(Z));
  const int64_t dims[3] = {X, Y, Z};
  tbb::parallel_for(int64_t(0), Z, [&](int64_t z) {
    Acc acc;
    for (int64_t y = 0; y < Y; ++y)
      for (int64_t x = 0; x < X; ++x) {
        const int64_t p[3] = {x, y, z};
        const float* s = v.data.data() + size_t((z * Y + y) * X + x) * ch;
        // next to a boundary plane of axis b that has cubes on both sides
        auto near_plane = [&](int b) {
          const int64_t m = p[b] % cv;
          return (m == 0 && p[b] > 0) || (m == cv - 1 && p[b] + 1 < dims[b]);
        };
        for (int a = 0; a < 3; ++a) {
          if (p[a] + 1 >= dims[a]) continue;
          const size_t stride = a == 0 ? 1 : a == 1 ? size_t(X) : size_t(X * Y);
          const float* t = s + stride * ch;
          float d = 0;
          for (int k = 0; k < ch; ++k) d += std::fabs(t[k] - s[k]);
          int cls = 0;
          if ((p[a] + 1) % cv == 0) cls = near_plane((a + 1) % 3) || near_plane((a + 2) % 3) ? 2 : 1;
          acc.sum[cls] += d;
          ++acc.n[cls];
        }
      }
    per_z[size_t(z)] = acc;
  });
  Acc total;
  for (const Acc& a : per_z)
    for (int c = 0; c < 3; ++c) {
      total.sum[c] += a.sum[c];
      total.n[c] += a.n[c];
    }
  r.inside_pairs = total.n[0];
  r.face_pairs = total.n[1];
  r.edge_pairs = total.n[2];
  r.inside_mean = total.n[0] ? total.sum[0] / double(total.n[0]) : 0;
  r.face_mean = total.n[1] ? total.sum[1] / double(total.n[1]) : 0;
  r.edge_mean = total.n[2] ? total.sum[2] / double(total.n[2]) : 0;
  if (r.inside_mean > 0) {
    r.face = r.face_mean / r.inside_mean;
    r.edge = r.edge_mean / r.inside_mean;
  }
  return r;
}

}  // namespace limner
