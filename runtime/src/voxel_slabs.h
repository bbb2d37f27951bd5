// A per-voxel section read slab by slab (whole z layers), so that a section is checked and
// uploaded without the process ever holding all of it decoded. No GL here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "limner/pack.h"
#include "limner/result.h"

namespace limner::rt {

class SlabReader {
 public:
  // Slabs of about this many bytes (whole layers, at least one).
  static constexpr uint64_t kSlabBytes = uint64_t(2) << 20;
  // Sections up to this size are decoded whole, in one call, and served as one slab: zstd's
  // stream costs a window buffer and a copy, which pay off only where a section is large.
  static constexpr uint64_t kWholeUpTo = uint64_t(32) << 20;

  // `entry` is a section of `reader` with dims x voxel_bytes bytes (shape-checked by the caller);
  // its checksum is verified here.
  static Result<SlabReader> open(const PackReader& reader, const pack::SectionEntry& entry,
                                 const std::array<uint32_t, 3>& dims, uint32_t voxel_bytes,
                                 uint64_t slab_bytes = kSlabBytes, uint64_t whole_up_to = kWholeUpTo);

  uint32_t layers_per_slab() const { return layers_per_slab_; }
  uint32_t next_layer() const { return next_layer_; }
  bool done() const { return next_layer_ >= dims_[2]; }
  uint64_t first_voxel() const { return uint64_t(next_layer_) * dims_[0] * dims_[1]; }
  // The next min(layers, layers left) layers into `out` (resized to fit), as a span of it (of the
  // decoded section instead, when it was small).
  Result<std::span<const std::byte>> next(uint32_t layers, std::vector<std::byte>& out);
  // Drops the section's mapped pages once it has been read through.
  void release() const;

 private:
  SlabReader(const PackReader& reader, const pack::SectionEntry& entry) : reader_(&reader), entry_(&entry) {}
  const PackReader* reader_;
  const pack::SectionEntry* entry_;
  std::optional<SectionStream> stream_;  // a large section
  SectionData whole_;                    // or a small one, decoded
  std::array<uint32_t, 3> dims_{};
  uint64_t layer_bytes_ = 0;
  uint32_t layers_per_slab_ = 1;
  uint32_t next_layer_ = 0;
};

}  // namespace limner::rt
