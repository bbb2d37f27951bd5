// Pieces shared by the pack reader and writers (not part of the public API).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "limner/pack.h"
#include "limner/pack_format.h"
#include "limner/result.h"
#include "limner/temp_file.h"

namespace limner::detail {

constexpr uint64_t align_up(uint64_t v, uint64_t a) { return (v + a - 1) / a * a; }

// "section 2 (SVOL id 0, table entry at byte 1216)"
std::string describe_section(const pack::SectionEntry& e, size_t index, uint64_t entry_offset);

// Checks what an entry says about itself: codec, element type, rank, dims, channels, sizes, and the
// kind-specific shape rules of SPEC.md. Returns a reason (without the section prefix) or nothing.
std::optional<std::string> check_entry_shape(const pack::SectionEntry& e);

// validate(): the payload rules of every known kind and the rules that tie sections together,
// through the section views (pack_validate.cpp). Checksums are verified already.
Status validate_payloads(const PackReader& reader);
// META is UTF-8 (SPEC.md "META").
bool is_utf8(std::span<const std::byte> s);

// BNDY (pack_boundary.cpp): the entry's shape, checked at open.
std::optional<std::string> check_boundary_shape(const pack::SectionEntry& e);

// LABL, GRAD, BRCK (pack_gpu_validate.cpp): the entry's shape, and validate()'s recomputation.
std::optional<std::string> check_gpu_shape(const pack::SectionEntry& e);
Status check_gpu_sections(const PackReader& reader);

// Fills an entry from a shape (offset, sizes and checksum are left to the caller).
pack::SectionEntry entry_from_shape(uint32_t kind, uint32_t id, const SectionShape& shape, pack::Codec codec);

// The checks on a zstd section's frame before anything is allocated (SPEC.md section 6): one
// frame, its content size recorded and equal to raw_size, blocks that can produce that many bytes.
Status check_zstd_frame(std::span<const std::byte> stored, uint64_t raw_size, const std::string& name);
// A SectionStream over stored bytes that passed those checks (pack_stream.cpp).
Result<SectionStream> make_section_stream(std::span<const std::byte> stored, bool zstd, uint64_t raw_size,
                                          std::string name);

// Compresses `bytes` as one zstd frame with its content size.
Result<std::vector<std::byte>> zstd_compress(std::span<const std::byte> bytes, int level);

// The 128-byte header for a pack of `file_size` bytes whose table holds `count` entries at
// `table_offset`.
pack::FileHeader make_header(uint64_t table_offset, uint32_t count, uint64_t file_size, uint64_t required_features,
                             uint64_t table_checksum);

// Header checksum: bytes [0,120) and, for a newer minor with a larger header, [128, header_size).
uint64_t header_checksum(std::span<const std::byte> header_bytes);

// TempFile (atomic output) is public: limner/temp_file.h.

}  // namespace limner::detail
