// Periodic volume levels: down (box mean) and up (trilinear) by a factor of two.
#include <tbb/parallel_for.h>

#include <cmath>

#include "solid/solid_internal.h"

namespace limner::solid {

Grid half_grid(const Grid& g) {
  Grid h;
  h.dims = {g.dims[0] / 2, g.dims[1] / 2, g.dims[2] / 2};
  h.channels = g.channels;
  h.values.assign(size_t(h.voxels()) * size_t(h.channels), 0.0f);
  for (int64_t z = 0; z < g.dims[2]; ++z)
    for (int64_t y = 0; y < g.dims[1]; ++y)
      for (int64_t x = 0; x < g.dims[0]; ++x)
        for (int c = 0; c < g.channels; ++c)
          h.values[size_t(h.wrap_index(x / 2, y / 2, z / 2)) * size_t(h.channels) + size_t(c)] +=
              0.125f * g.values[size_t(g.wrap_index(x, y, z)) * size_t(g.channels) + size_t(c)];
  return h;
}

Grid double_grid(const Grid& g) {
  Grid d;
  d.dims = {g.dims[0] * 2, g.dims[1] * 2, g.dims[2] * 2};
  d.channels = g.channels;
  d.values.resize(size_t(d.voxels()) * size_t(d.channels));
  tbb::parallel_for(int64_t(0), d.dims[2], [&](int64_t z) {
    for (int64_t y = 0; y < d.dims[1]; ++y)
      for (int64_t x = 0; x < d.dims[0]; ++x) {
        const int64_t p[3] = {x, y, z};
        int64_t base[3];
        float t[3];
        for (int a = 0; a < 3; ++a) {
          const float s = (float(p[a]) + 0.5f) * 0.5f - 0.5f;
          base[a] = int64_t(std::floor(s));
          t[a] = s - float(base[a]);
        }
        float* out = d.values.data() + size_t(d.wrap_index(x, y, z)) * size_t(d.channels);
        for (int c = 0; c < d.channels; ++c) out[c] = 0;
        for (int corner = 0; corner < 8; ++corner) {
          float w = 1;
          int64_t q[3];
          for (int a = 0; a < 3; ++a) {
            const bool hi = corner >> a & 1;
            q[a] = base[a] + hi;
            w *= hi ? t[a] : 1 - t[a];
          }
          const float* in = g.values.data() + size_t(g.wrap_index(q[0], q[1], q[2])) * size_t(g.channels);
          for (int c = 0; c < d.channels; ++c) out[c] += w * in[c];
        }
      }
  });
  return d;
}

}  // namespace limner::solid
