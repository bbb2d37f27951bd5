// Wang cube tilings: which cube of a k-colour set sits in each cell of a 3D grid.
// Face colours of a cube index follow pack::cube_faces() (format/SPEC.md "Cube index table").
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "limner/result.h"

namespace limner {

// Deterministic, platform-independent PRNG (splitmix64). std:: distributions differ between
// standard libraries, so every random choice in the baker goes through these helpers.
struct SplitMix64 {
  uint64_t state;
  explicit SplitMix64(uint64_t seed) : state(seed) {}
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Integer in [0, n) (n > 0); the modulo bias is negligible for the small n used here.
  uint64_t below(uint64_t n) { return next() % n; }
  double unit() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

// A seed for a sub-task derived from a parent seed and a stream number (order-independent).
inline uint64_t derive_seed(uint64_t seed, uint64_t stream) {
  SplitMix64 g(seed ^ (stream * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
  g.next();
  return g.next();
}

struct Tiling {
  std::array<uint32_t, 3> dims{0, 0, 0};  // cells along x, y, z
  uint32_t colours = 2;                   // colours per axis (k); the set has k^4 cubes
  uint64_t seed = 0;
  std::vector<uint16_t> cells;  // cube index per cell, x fastest

  size_t cell_count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  size_t index(uint32_t x, uint32_t y, uint32_t z) const { return x + size_t(dims[0]) * (y + size_t(dims[1]) * z); }
  uint16_t at(uint32_t x, uint32_t y, uint32_t z) const { return cells[index(x, y, z)]; }
};

// Stochastic scanline tiling (x fastest, then y, then z): each cell's -x, -y, -z colours are
// fixed by its already placed neighbours (random colours on the grid's low borders) and one of
// the k matching cubes is picked uniformly. Errors: a zero dim, colours outside [2, 16], or more
// than 2^28 cells.
Result<Tiling> make_tiling(std::array<uint32_t, 3> dims, uint32_t colours, uint64_t seed);

// Every pair of touching faces has the same colour and every index is < k^4.
// The message names the first bad cell and axis.
Status validate_tiling(const Tiling& tiling);

// True when shifting the tiling by p cells along `axis` (0..2) maps it onto itself wherever
// both cells exist (0 < p < dims[axis]).
bool tiling_has_period(const Tiling& tiling, int axis, uint32_t period);

}  // namespace limner
