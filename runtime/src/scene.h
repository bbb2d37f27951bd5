// CPU side of a loaded pack: every section the renderer uses, validated and in the layout the GPU
// textures take, but for the per-voxel ones, which the renderer streams. No GL here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "limner/pack.h"
#include "limner/pack_format.h"
#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "limner/result.h"

namespace limner::rt {

using pack::kMaxObjects;                         // label texture holds object index + 1 in 8 bits
inline constexpr uint32_t kValueLutSize = 1024;  // value -> object lookup for value-range objects

struct Scene {
  // SVOL
  std::array<uint32_t, 3> dims{};
  std::array<float, 3> spacing{1, 1, 1};
  int32_t value_offset = 0;  // SVOL params[0]: a u8/u16 texel s is the value s + value_offset
  float value_min = 0, value_max = 1;
  uint8_t element_type = pack::kElemU8;
  std::vector<uint16_t> volume_norm;  // f32 packs only: normalised to 0..65535 (ES has no filterable R32F)

  // The per-voxel sections are streamed into their textures by the renderer (Renderer::upload),
  // a slab at a time, so that the process never holds one decoded. Here: their entries, shape-
  // checked, and the reader they are in, which must live until the renderer is created.
  const PackReader* reader = nullptr;
  const pack::SectionEntry* volume_entry = nullptr;     // SVOL u8 / u16 (f32: volume_norm)
  const pack::SectionEntry* labels_entry = nullptr;     // LABL (segmented packs): object index + 1, 0 = none
  const pack::SectionEntry* gradients_entry = nullptr;  // GRAD: RGBA8, unless the renderer derives it
  bool gradients_derived = false;                       // SVOL params[1] = 1
  // BNDY (optional): object index + 1 and kBoundaryMixed | margin per voxel (RG8). Its entry and
  // max_object; `data` stays empty. Its object bytes must equal LABL's (checked as both stream).
  std::optional<BoundaryView> boundary;
  // BRCK: value range and objects per brick, for empty-space skipping.
  BrickGrid bricks;

  // TILE
  std::array<uint32_t, 3> tiling_dims{};
  std::vector<uint16_t> tiling;
  bool tiling_oblique = false;  // the lattice is turned by pack::kObliqueTiling about the volume's centre
  uint32_t tiling_space = 0;    // pack::TilingSpace: voxel or metric lookup

  // ATLS
  std::array<uint32_t, 3> atlas_dims{};
  uint32_t slot_size = 0, set_count = 0, colours = 0, layers_per_set = 0;
  uint32_t atlas_gutter = 0;  // ATLS params[4]: texels of neighbour gutter around each cube
  SectionData atlas;          // RGBA8, as stored (a view when codec none)

  // OBJS
  std::vector<pack::ObjectParams> objects;

  // OTFN: tables[t][g][n], value fastest. Without a section: one linear ramp.
  uint32_t tf_entries = 0, tf_gradient_bins = 1, tf_tables = 0;
  std::vector<float> tf;

  // Value -> object index + 1 for objects flagged kObjectByValueRange (0 = none), over
  // kValueLutSize equal bins of the normalised value.
  std::vector<uint8_t> value_lut;
  bool has_value_objects = false;  // any record flagged by value range (shown or not)

  size_t voxel_count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  size_t index(uint32_t x, uint32_t y, uint32_t z) const { return (size_t(z) * dims[1] + y) * dims[0] + x; }
};

// Reads and checks everything but the per-voxel payloads, which the renderer checks as it streams
// them (section checksums included). Errors name the section and field.
Result<Scene> load_scene(const PackReader& reader);

// Value -> object table over the objects shown: `visible` per object, or the pack's visible flags
// (SPEC: the first visible value-range record whose range holds the value).
void build_value_lut(Scene& scene, const std::vector<bool>* visible);

}  // namespace limner::rt
