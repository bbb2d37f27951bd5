// The std140 "Objects" uniform block, owned here: format/contract/gen_contract.py writes its GLSL
// declaration (shaders/contract.glsl) and the web renderer's numbers from this file, and
// tests/runtime/test_std140.cpp compares these offsets with what the GL compiler reports.
#pragma once

#include <cstddef>
#include <cstdint>

namespace limner::rt {

enum GpuObjectFlags : int32_t { kGpuVisible = 1, kGpuHasCubes = 2, kGpuCutaway = 4 };

struct GpuObject {
  float silhouette[4];  // rgb, strength
  float shading[4];     // ambient, diffuse, opacity, render scale
  float extra[4];       // 1 / render scale, opacity table row coordinate, cube size C, unused
  int32_t info[4];      // flags, atlas set, C, opacity table
};
static_assert(sizeof(GpuObject) == 64);
static_assert(offsetof(GpuObject, silhouette) == 0);
static_assert(offsetof(GpuObject, shading) == 16);
static_assert(offsetof(GpuObject, extra) == 32);
static_assert(offsetof(GpuObject, info) == 48);

inline constexpr int kGpuObjectSlots = 256;  // array length in the GLSL block
struct GpuObjectBlock {
  GpuObject objects[kGpuObjectSlots];
};
static_assert(sizeof(GpuObjectBlock) == 16384);  // the minimum GL_MAX_UNIFORM_BLOCK_SIZE

}  // namespace limner::rt
