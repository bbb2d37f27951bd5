// Typed, validated views of a pack's sections: the one reading of the contract in SPEC.md that
// the runtime, the baker, the tools and validate share. A read_x() decodes its section (zero
// copy for codec none, an owned buffer for zstd), checks every rule of SPEC.md that the view's
// users rely on, and returns an error naming the section (FourCC), the field and the byte
// offset. A view only exists when its section is sound, so its accessors need no checks.
// (The 1.2 GPU sections LABL, GRAD and BRCK have their views in limner/pack_gpu.h.)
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

// How a read_x() reads its section's bytes.
struct ViewOptions {
  bool verify_checksum = true;  // xxHash64 of the stored bytes before decoding (validate has done it)
  // read_volume and read_boundary only: false checks the entry and leaves `data` empty, for a
  // caller that streams the payload (PackReader::stream) and checks it piece by piece.
  bool decode = true;
};

// SVOL: the scalar volume.
struct VolumeView {
  std::array<uint32_t, 3> dims{};
  std::array<float, 3> spacing{1, 1, 1};  // mm, finite and > 0
  uint8_t element_type = pack::kElemU8;   // u8, u16 or f32
  float value_min = 0, value_max = 0;     // value_range: finite, min <= max
  int32_t value_offset = 0;               // params[0]: a u8/u16 voxel s is the value s + value_offset
  bool gradients_derived = false;         // params[1] = 1: no GRAD section; the player derives it
  SectionData data;                       // voxel_count() elements of element_type, x fastest
  pack::SectionEntry entry{};             // the table entry it was read from (for messages)

  size_t voxel_count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  std::span<const std::byte> bytes() const { return data.bytes(); }
  template <class T>
  std::span<const T> values() const {
    return data.as<T>();
  }  // T matches element_type
};
Result<VolumeView> read_volume(const PackReader& reader, ViewOptions options = {});
// Validation only: every voxel lies in [value_min, value_max] (f32: and is finite).
Status check_volume_values(const VolumeView& volume);

// OBJS: 1..kMaxObjects records of raw_size / count >= 160 bytes; each is read from its first
// 160 bytes (a newer minor appends fields). Segmented records (without the by-value-range bit)
// have unique non-zero labels; names are NUL-terminated; every float is finite; a record with
// cubes has render_scale > 0 and cube_size > 0.
class ObjectTable {
 public:
  uint32_t count() const { return count_; }
  uint32_t record_size() const { return record_size_; }
  pack::ObjectParams operator[](uint32_t index) const;  // index < count()
  std::vector<pack::ObjectParams> to_vector() const;
  bool any_with_cubes() const;
  const pack::SectionEntry& entry() const { return entry_; }

 private:
  friend Result<ObjectTable> read_objects(const PackReader&, ViewOptions);
  SectionData data_;
  pack::SectionEntry entry_{};
  uint32_t count_ = 0, record_size_ = 0;
};
Result<ObjectTable> read_objects(const PackReader& reader, ViewOptions options = {});

// ATLS: the cube atlas, RGBA8, dims 4S x 4S x (M*L*S). S in 1 + 2G..kMaxAtlasSlotSize, M in
// 1..kMaxAtlasSets, k in kMinColours..kMaxColours, L = atlas_layers(k), G in 0..kMaxAtlasGutter
// (1 only with feature bit 1). With `objects`, every record with cubes names a set < M whose
// cube_size + 2G <= S.
struct AtlasView {
  uint32_t slot_size = 0, set_count = 0, colours = 0, layers_per_set = 0, gutter = 0;
  std::array<uint32_t, 3> dims{};
  SectionData data;            // 4 bytes per texel, x fastest
  pack::SectionEntry entry{};  // the table entry it was read from (for messages)

  std::span<const uint8_t> texels() const { return data.as<uint8_t>(); }
  size_t texel_index(uint32_t x, uint32_t y, uint32_t z) const { return (size_t(z) * dims[1] + y) * dims[0] + x; }
};
Result<AtlasView> read_atlas(const PackReader& reader, const ObjectTable* objects = nullptr, ViewOptions options = {});
// Validation only (SPEC.md ATLS): in every slot of a set that an object uses, the cube and its
// gutter have alpha 255 and every other texel of the slot is (0, 0, 0, 0).
Status check_atlas_unused_texels(const AtlasView& atlas, const ObjectTable& objects);

// TILE: one cube index per cell, u8 (k^4 <= 256) or u16; every cell holds a cube < k^4 and
// neighbouring faces match (SPEC.md "Validity"). With `atlas`, k equals the atlas's.
struct TilingView {
  std::array<uint32_t, 3> dims{};
  uint32_t colours = 0, seed = 0;
  bool oblique = false;  // params[4] = kTilingOblique: the lattice is turned (SPEC.md "Texture lookup")
  uint32_t lookup_space = pack::kTilingVoxelSpace;  // params[5]: pack::lookup_axis_scale's units
  uint8_t element_type = pack::kElemU8;
  SectionData data;
  pack::SectionEntry entry{};  // the table entry it was read from (for messages)

  size_t cell_count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  uint32_t cube(size_t cell) const;  // cell < cell_count()
  uint32_t cube(uint32_t x, uint32_t y, uint32_t z) const { return cube((size_t(z) * dims[1] + y) * dims[0] + x); }
};
Result<TilingView> read_tiling(const PackReader& reader, const AtlasView* atlas = nullptr, ViewOptions options = {});

// OTFN: f32 in [0, 1]; rank 2 (N, T) or rank 3 (N, G, T), N in kMinOpacityEntries..
// kMaxOpacityEntries, G in 1..kMaxGradientBins, T in 1..kMaxOpacityTables. With `objects`, every
// record's opacity_tf < T.
struct OpacityView {
  uint32_t entries = 0, gradient_bins = 1, tables = 0;
  SectionData data;
  pack::SectionEntry entry{};  // the table entry it was read from (for messages)

  std::span<const float> values() const { return data.as<float>(); }  // n + N * (g + G * t)
};
Result<OpacityView> read_opacity(const PackReader& reader, const ObjectTable* objects = nullptr,
                                 ViewOptions options = {});

// BNDY: u8 x 2 per voxel with the SVOL dims; value_range = (0, max object) with max <= the OBJS
// count; every object byte <= max and every margin 1..127. (The mixed flags are validation's:
// check_boundary_mixed_flags.)
struct BoundaryView {
  std::array<uint32_t, 3> dims{};
  uint32_t max_object = 0;
  SectionData data;
  pack::SectionEntry entry{};  // the table entry it was read from (for messages)

  std::span<const pack::BoundaryTexel> texels() const { return data.as<pack::BoundaryTexel>(); }
};
Result<BoundaryView> read_boundary(const PackReader& reader, const VolumeView& volume, const ObjectTable& objects,
                                   ViewOptions options = {});
Status check_boundary_mixed_flags(const BoundaryView& boundary);
// BNDY's payload rules (object <= max_object, margin 1..127) on the texels of voxels
// [first, first + texels.size()); read_boundary applies them to the whole payload.
Status check_boundary_texels(const BoundaryView& boundary, std::span<const pack::BoundaryTexel> texels, uint64_t first);

}  // namespace limner
