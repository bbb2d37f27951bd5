// Stochastic scanline Wang cube tilings and their validation.
#include "limner/tiling.h"

#include <string>

#include "cubes/text.h"
#include "limner/pack_format.h"

namespace limner {

Result<Tiling> make_tiling(std::array<uint32_t, 3> dims, uint32_t colours, uint64_t seed) {
  if (dims[0] == 0 || dims[1] == 0 || dims[2] == 0)
    return make_error(Errc::invalid_argument,
                      text::cat("tiling dims must be positive, got ", dims[0], ",", dims[1], ",", dims[2]));
  if (colours < 2 || colours > 16)
    return make_error(Errc::invalid_argument, text::cat("tiling colours must be in [2, 16], got ", colours));
  const uint64_t cells = uint64_t(dims[0]) * dims[1] * dims[2];
  if (cells > pack::kMaxTilingCells)
    return make_error(Errc::invalid_argument, text::cat("tiling of ", cells, " cells is over the limit of 2^28"));

  Tiling t;
  t.dims = dims;
  t.colours = colours;
  t.seed = seed;
  t.cells.resize(size_t(cells));
  SplitMix64 rng(seed);
  const uint32_t k = colours;
  for (uint32_t z = 0; z < dims[2]; ++z)
    for (uint32_t y = 0; y < dims[1]; ++y)
      for (uint32_t x = 0; x < dims[0]; ++x) {
        // Border cells have no neighbour on that side: its colour is free, drawn at random.
        const uint32_t a = x > 0 ? pack::cube_faces(t.at(x - 1, y, z), k).pos_x : uint32_t(rng.below(k));
        const uint32_t b = y > 0 ? pack::cube_faces(t.at(x, y - 1, z), k).pos_y : uint32_t(rng.below(k));
        const uint32_t c = z > 0 ? pack::cube_faces(t.at(x, y, z - 1), k).pos_z : uint32_t(rng.below(k));
        const uint32_t j = uint32_t(rng.below(k));
        t.cells[t.index(x, y, z)] = uint16_t(pack::cube_index(a, b, c, j, k));
      }
  return t;
}

Status validate_tiling(const Tiling& t) {
  if (t.dims[0] == 0 || t.dims[1] == 0 || t.dims[2] == 0)
    return make_error(Errc::invalid_argument, "tiling has a zero dim");
  if (t.colours < 2 || t.colours > 16)
    return make_error(Errc::invalid_argument, text::cat("tiling colours ", t.colours, " outside [2, 16]"));
  if (t.cells.size() != t.cell_count())
    return make_error(Errc::corrupt, text::cat("tiling holds ", t.cells.size(), " cells, dims need ", t.cell_count()));
  const uint32_t k = t.colours, n = pack::cube_count(k);
  auto where = [](uint32_t x, uint32_t y, uint32_t z) { return text::cat("(", x, ",", y, ",", z, ")"); };
  for (uint32_t z = 0; z < t.dims[2]; ++z)
    for (uint32_t y = 0; y < t.dims[1]; ++y)
      for (uint32_t x = 0; x < t.dims[0]; ++x) {
        const uint32_t i = t.at(x, y, z);
        if (i >= n)
          return make_error(Errc::corrupt,
                            text::cat("tiling cell ", where(x, y, z), " holds cube ", i, " of a ", n, "-cube set"));
        const pack::CubeFaces f = pack::cube_faces(i, k);
        if (x > 0 && t.at(x - 1, y, z) < n && pack::cube_faces(t.at(x - 1, y, z), k).pos_x != f.neg_x)
          return make_error(Errc::corrupt,
                            text::cat("tiling cell ", where(x, y, z), ": -x face does not match its neighbour"));
        if (y > 0 && t.at(x, y - 1, z) < n && pack::cube_faces(t.at(x, y - 1, z), k).pos_y != f.neg_y)
          return make_error(Errc::corrupt,
                            text::cat("tiling cell ", where(x, y, z), ": -y face does not match its neighbour"));
        if (z > 0 && t.at(x, y, z - 1) < n && pack::cube_faces(t.at(x, y, z - 1), k).pos_z != f.neg_z)
          return make_error(Errc::corrupt,
                            text::cat("tiling cell ", where(x, y, z), ": -z face does not match its neighbour"));
      }
  return {};
}

bool tiling_has_period(const Tiling& t, int axis, uint32_t p) {
  if (axis < 0 || axis > 2 || p == 0 || p >= t.dims[size_t(axis)]) return false;
  std::array<uint32_t, 3> hi = t.dims;
  hi[size_t(axis)] -= p;
  for (uint32_t z = 0; z < hi[2]; ++z)
    for (uint32_t y = 0; y < hi[1]; ++y)
      for (uint32_t x = 0; x < hi[0]; ++x) {
        const uint32_t xs = x + (axis == 0 ? p : 0), ys = y + (axis == 1 ? p : 0), zs = z + (axis == 2 ? p : 0);
        if (t.at(x, y, z) != t.at(xs, ys, zs)) return false;
      }
  return true;
}

}  // namespace limner
