// The content of the golden pack, as formulas. make_golden.cpp writes these; the golden test
// recomputes every expected byte from the same formulas independently of the writer and compares
// them with the committed file, so a reader that changes what it returns is caught.
#pragma once

#include <cstdint>

namespace limner::golden {

// SVOL: u8, 8 x 6 x 4, x fastest.
inline constexpr uint32_t kVolX = 8, kVolY = 6, kVolZ = 4;
constexpr uint8_t volume_value(uint32_t x, uint32_t y, uint32_t z) { return uint8_t((x * 7 + y * 13 + z * 29) % 251); }
inline constexpr float kSpacing[3] = {0.5f, 0.75f, 1.25f};

// MASK label of a voxel (written as an OpenVDB Int32Grid "labels").
constexpr int32_t mask_label(uint32_t x, uint32_t, uint32_t z) { return z == 0 ? 0 : (x < 4 ? 1 : 2); }

// TILE: 3 x 3 x 2 cells, k = 2, scanline choice j = (i + j + k) mod 2 (see make_golden.cpp).
inline constexpr uint32_t kTileX = 3, kTileY = 3, kTileZ = 2, kTileSeed = 1234;

// ATLS: S = 2, M = 2 sets, k = 2, L = 1; set 1 has cube size 1.
inline constexpr uint32_t kSlot = 2, kSets = 2;
inline constexpr uint32_t kCubeSize[kSets] = {2, 1};
// RGBA of texel (u, v, w) inside the slot of cube c of set m (for u, v, w < cube size).
constexpr uint8_t atlas_channel(uint32_t m, uint32_t c, uint32_t u, uint32_t v, uint32_t w, uint32_t ch) {
  switch (ch) {
    case 0: return uint8_t(c * 16 + u);
    case 1: return uint8_t(m * 100 + v * 10 + w);
    case 2: return uint8_t(255 - c * 8 - m);
    default: return 255;
  }
}

// OTFN: N = 8 entries, T = 2 tables: a ramp and a step.
inline constexpr uint32_t kTfEntries = 8, kTfTables = 2;
inline float opacity_value(uint32_t n, uint32_t t) { return t == 0 ? float(n) / 7.0f : (n >= 4 ? 1.0f : 0.0f); }

inline constexpr char kMetaJson[] =
    R"({"tool":"make_golden","tool_version":"1","format_version":"1.0","recipe":{"note":"golden pack of format 1.0"},)"
    R"("inputs":[],"timings_s":{},"objects":[{"label":1,"name":"left","input_hash":"0000000000000011"},)"
    R"({"label":2,"name":"right","input_hash":"0000000000000022"}]})";

}  // namespace limner::golden
