// Typed views of the GPU-ready sections of format 1.2 (SPEC.md "LABL", "GRAD", "BRCK"): what a
// player uploads as it reads it. Each read_* checks the entry's shape against the volume and
// the object count before decoding, then the payload's own rules, and names the section and the
// byte offset of the first fault.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "limner/pack.h"
#include "limner/pack_format.h"
#include "limner/result.h"

namespace limner {

// LABL: OBJS index + 1 per voxel (x fastest), ready for an R8UI texture.
struct LabelsView {
  std::array<uint32_t, 3> dims{};
  SectionData data;
  std::span<const uint8_t> texels() const { return data.as<uint8_t>(); }
};

// GRAD: RGBA8 per voxel, ready for a linearly filtered RGBA8 texture.
struct GradientsView {
  std::array<uint32_t, 3> dims{};
  SectionData data;
  std::span<const uint8_t> texels() const { return data.as<uint8_t>(); }  // 4 bytes per voxel
};

// BRCK, decoded into flat arrays (a few hundred KiB at most, so it is copied out of the payload).
struct BrickGrid {
  uint32_t brick = pack::kDefaultBrickSize;
  std::array<uint32_t, 3> dims{};        // brick grid: ceil(volume dims / brick)
  std::vector<pack::BrickRange> ranges;  // per brick, x fastest
  std::vector<uint32_t> offsets;         // count + 1: brick i holds objects[offsets[i], offsets[i+1])
  std::vector<uint8_t> objects;          // OBJS index + 1, strictly ascending per brick
  size_t count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
};

// The brick grid a volume of `volume_dims` has for brick size `brick` (0 on a zero dim).
std::array<uint32_t, 3> brick_grid_dims(const std::array<uint32_t, 3>& volume_dims, uint32_t brick);

// Errc::not_found when the section is absent (callers decide whether that is an error).
Result<LabelsView> read_labels(const PackReader& reader, const std::array<uint32_t, 3>& volume_dims,
                               uint32_t object_count);
Result<GradientsView> read_gradients(const PackReader& reader, const std::array<uint32_t, 3>& volume_dims);

// For a caller that streams a per-voxel section (PackReader::stream) instead of reading it whole:
// the LABL (1 channel) or GRAD (4 channels) entry, its shape checked as read_labels and
// read_gradients check it, and LABL's payload rule on the texels of voxels [first, first + size).
Result<const pack::SectionEntry*> voxel_section_entry(const PackReader& reader, uint32_t kind, uint8_t channels,
                                                      const std::array<uint32_t, 3>& volume_dims);
Status check_labels(std::span<const uint8_t> texels, uint32_t object_count, uint64_t first);
Result<BrickGrid> read_bricks(const PackReader& reader, const std::array<uint32_t, 3>& volume_dims,
                              uint32_t object_count);

// The BRCK payload of a grid (SPEC.md layout), and the same checks read_bricks makes on one.
std::vector<std::byte> encode_bricks(const BrickGrid& grid);
Result<BrickGrid> decode_bricks(std::span<const std::byte> payload, const std::array<uint32_t, 3>& grid_dims,
                                uint32_t brick, uint32_t entries, uint32_t object_count);

// ---- Making them (the normative reference: the baker writes these, validate recomputes them) ----

// The SVOL section as stored: element type u8, u16 or f32, x fastest.
struct StoredVolume {
  std::array<uint32_t, 3> dims{};
  std::array<float, 3> spacing{1, 1, 1};
  uint8_t element_type = pack::kElemU8;
  float value_min = 0, value_max = 1;
  std::span<const std::byte> bytes;
  int32_t value_offset = 0;  // SVOL params[0]: u8/u16 voxel s is the value s + value_offset
  size_t voxel_count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
};

// round(n(v) * 65535) per voxel, n = (v - min) / (max - min) clamped to [0, 1] (non-finite: 0).
std::vector<uint16_t> normalised_values(const StoredVolume& volume);

struct Gradients {
  std::vector<uint8_t> texels;  // RGBA8 per voxel, SPEC.md GRAD
  float max_magnitude = 0;      // largest |g| before clamping
};
Gradients compute_gradients(std::span<const uint16_t> normalised, const std::array<uint32_t, 3>& dims,
                            const std::array<float, 3>& spacing);

// Value range and objects per brick; `labels` (OBJS index + 1 per voxel) may be empty.
BrickGrid compute_bricks(std::span<const uint16_t> normalised, std::span<const uint8_t> labels,
                         const std::array<uint32_t, 3>& dims, uint32_t brick);

// Adds BRCK, GRAD when `gradients` is kGradientsStored (always codec none: it is uploaded in
// place) and, when `labels` is not empty, LABL (with `codec`) to `writer`. The SVOL section the
// caller writes must say the same in its params[kVolumeGradients].
Status add_gpu_sections(PackWriter& writer, const StoredVolume& volume, std::span<const uint8_t> labels,
                        pack::Codec codec, pack::VolumeGradients gradients, uint32_t brick = pack::kDefaultBrickSize);

}  // namespace limner
