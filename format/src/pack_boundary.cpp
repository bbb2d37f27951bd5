// BNDY, the object boundary field (SPEC.md): shape, payload and cross-section rules.
#include <algorithm>
#include <cmath>

#include "pack_internal.h"

namespace limner::detail {

namespace {

const pack::SectionEntry* first_of(std::span<const pack::SectionEntry> entries, uint32_t kind) {
  for (const auto& e : entries)
    if (e.kind == kind && e.id == 0) return &e;
  return nullptr;
}

}  // namespace

std::optional<std::string> check_boundary_shape(const pack::SectionEntry& e) {
  if (e.element_type != pack::kElemU8 || e.channels != 2 || e.rank != 3)
    return std::string("BNDY must be u8 with 2 channels (object, margin), rank 3 (dims = volume dims)");
  const float top = e.value_range[1];
  if (e.value_range[0] != 0 || !(top >= 0 && top <= 255 && top == std::floor(top)))
    return "BNDY value_range must be (0, the largest object value 0..255), is (" + std::to_string(e.value_range[0]) +
           ", " + std::to_string(top) + ")";
  return std::nullopt;
}

std::optional<std::string> check_boundary_payload(const pack::SectionEntry& e, std::span<const std::byte> data) {
  const size_t nx = e.dims[0], ny = e.dims[1], nz = e.dims[2];
  const auto object = [&](size_t x, size_t y, size_t z) { return uint8_t(data[2 * ((z * ny + y) * nx + x)]); };
  const auto top = uint32_t(e.value_range[1]);
  for (size_t z = 0; z < nz; ++z)
    for (size_t y = 0; y < ny; ++y)
      for (size_t x = 0; x < nx; ++x) {
        const size_t i = (z * ny + y) * nx + x;
        const uint8_t o = object(x, y, z), mm = uint8_t(data[2 * i + 1]);
        const auto at = [&] {
          return "voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ") (byte " +
                 std::to_string(2 * i) + " of the payload)";
        };
        if (o > top) return at() + ": object " + std::to_string(o) + " exceeds value_range max " + std::to_string(top);
        if ((mm & pack::kBoundaryMarginMask) == 0) return at() + ": margin is 0 (must be 1..127)";
        bool mixed = false;  // the cell to the +1 neighbours, clamped at the far faces
        for (int c = 1; c < 8 && !mixed; ++c)
          mixed = object(std::min(x + (c & 1), nx - 1), std::min(y + ((c >> 1) & 1), ny - 1),
                         std::min(z + (c >> 2), nz - 1)) != o;
        if (mixed != bool(mm & pack::kBoundaryMixed))
          return at() + ": mixed flag is " + std::to_string(int(bool(mm & pack::kBoundaryMixed))) + " but the cell " +
                 (mixed ? "holds two objects" : "holds one object");
      }
  return std::nullopt;
}

std::optional<std::string> check_boundary_across(std::span<const pack::SectionEntry> entries, uint32_t object_count) {
  const pack::SectionEntry* b = first_of(entries, pack::kKindBoundary);
  if (!b) return std::nullopt;
  const pack::SectionEntry* volume = first_of(entries, pack::kKindVolume);
  if (!volume || !first_of(entries, pack::kKindMask))
    return std::string("BNDY needs SVOL and MASK sections (it refines the mask's objects)");
  for (int i = 0; i < 3; ++i)
    if (b->dims[i] != volume->dims[i]) return std::string("BNDY dims differ from SVOL dims");
  if (uint32_t(b->value_range[1]) > object_count)
    return "BNDY names object " + std::to_string(uint32_t(b->value_range[1])) + " but OBJS holds " +
           std::to_string(object_count) + " objects";
  return std::nullopt;
}

}  // namespace limner::detail
