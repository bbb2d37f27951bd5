// SlabReader (see voxel_slabs.h).
#include "voxel_slabs.h"

#include <algorithm>
#include <new>
#include <string>

namespace limner::rt {

Result<SlabReader> SlabReader::open(const PackReader& reader, const pack::SectionEntry& entry,
                                    const std::array<uint32_t, 3>& dims, uint32_t voxel_bytes, uint64_t slab_bytes,
                                    uint64_t whole_up_to) {
  SlabReader s(reader, entry);
  s.dims_ = dims;
  s.layer_bytes_ = uint64_t(dims[0]) * dims[1] * voxel_bytes;
  if (s.layer_bytes_ * dims[2] != entry.raw_size)
    return make_error(Errc::corrupt, fourcc_string(entry.kind) + " section: raw_size " +
                                         std::to_string(entry.raw_size) + " is not its dims x " +
                                         std::to_string(voxel_bytes) + " bytes");
  if (entry.raw_size <= whole_up_to) {
    auto whole = reader.read(entry, /*verify_checksum=*/true);
    if (!whole) return std::move(whole).error();
    s.whole_ = std::move(*whole);
    s.layers_per_slab_ = std::max<uint32_t>(dims[2], 1);
    return s;
  }
  auto stream = reader.stream(entry, /*verify_checksum=*/true);
  if (!stream) return std::move(stream).error();
  s.stream_.emplace(std::move(stream).value());
  s.layers_per_slab_ = uint32_t(
      std::clamp<uint64_t>(slab_bytes / std::max<uint64_t>(s.layer_bytes_, 1), 1, std::max<uint32_t>(dims[2], 1)));
  return s;
}

Result<std::span<const std::byte>> SlabReader::next(uint32_t layers, std::vector<std::byte>& out) {
  layers = std::min(layers, dims_[2] - std::min(next_layer_, dims_[2]));
  const size_t bytes = size_t(layer_bytes_ * layers);
  if (!stream_) {
    const auto slab = whole_.bytes().subspan(size_t(layer_bytes_ * next_layer_), bytes);
    next_layer_ += layers;
    return slab;
  }
  try {
    if (out.size() < bytes) out.resize(bytes);
  } catch (const std::bad_alloc&) {
    return make_error(Errc::out_of_memory, fourcc_string(entry_->kind) + " section: cannot allocate a slab of " +
                                               std::to_string(bytes) + " bytes");
  }
  if (Status s = stream_->read(std::span(out.data(), bytes)); !s) return std::move(s).error();
  next_layer_ += layers;
  return std::span<const std::byte>(out.data(), bytes);
}

void SlabReader::release() const { reader_->release_pages(*entry_); }

}  // namespace limner::rt
