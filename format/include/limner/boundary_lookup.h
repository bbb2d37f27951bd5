// The object at a point of a BNDY boundary field (SPEC.md "BNDY"), on the CPU: the reference the
// shader (object_at in shaders/common.glsl) follows and the baker fits its margins against.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "limner/pack_format.h"

namespace limner::pack {

// Of the objects at 8 cell corners (corner c at offset (c & 1, (c >> 1) & 1, c >> 2)), the one
// whose interpolated signed margin sum_c w[c] * (object[c] == o ? m[c] : -m[c]) is largest; ties
// go to the earliest corner.
inline uint8_t boundary_winner(const uint8_t object[8], const float margin[8], const float weight[8]) {
  uint8_t best = object[0];
  float best_score = -1e30f;
  for (int i = 0; i < 8; ++i) {
    bool seen = false;
    for (int j = 0; j < i; ++j) seen = seen || object[j] == object[i];
    if (seen) continue;
    float score = 0;
    for (int j = 0; j < 8; ++j) score += weight[j] * (object[j] == object[i] ? margin[j] : -margin[j]);
    if (score > best_score) best_score = score, best = object[i];
  }
  return best;
}

// Object (OBJS index + 1, 0 none) at voxel-space point p (voxel i spans [i, i + 1)) of a field
// with dims d: the 8 voxel centres around p, clamped to the volume, trilinearly weighted.
inline uint8_t boundary_object_at(const BoundaryTexel* field, const uint32_t d[3], const float p[3]) {
  int base[3];
  float f[3];
  for (int a = 0; a < 3; ++a) {
    const float q = p[a] - 0.5f;
    base[a] = int(std::floor(q));
    f[a] = q - float(base[a]);
  }
  const auto at = [&](int c) {
    const int x = std::clamp(base[0] + (c & 1), 0, int(d[0]) - 1);
    const int y = std::clamp(base[1] + ((c >> 1) & 1), 0, int(d[1]) - 1);
    const int z = std::clamp(base[2] + (c >> 2), 0, int(d[2]) - 1);
    return field[(size_t(z) * d[1] + size_t(y)) * d[0] + size_t(x)];
  };
  const BoundaryTexel first = at(0);
  if (!(first.margin_mixed & kBoundaryMixed)) return first.object;
  uint8_t object[8];
  float margin[8], weight[8];
  for (int c = 0; c < 8; ++c) {
    const BoundaryTexel t = at(c);
    object[c] = t.object;
    margin[c] = float(t.margin_mixed & kBoundaryMarginMask);
    weight[c] = ((c & 1) ? f[0] : 1 - f[0]) * (((c >> 1) & 1) ? f[1] : 1 - f[1]) * ((c >> 2) ? f[2] : 1 - f[2]);
  }
  return boundary_winner(object, margin, weight);
}

}  // namespace limner::pack
