// Saving into an existing pack safely (views, looks): a new pack is built beside the old one from
// the old one's sections, copied byte for byte except those a change replaces, re-validated from
// its bytes, and renamed over the old pack only if that file is still the one that was opened.
// A failure at any point (a read-only folder, a full disk, a kill) leaves the old pack untouched.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "limner/pack.h"
#include "limner/result.h"

namespace limner {

// What identifies the file that was opened: a different size, modification time, inode or header
// checksum (which covers the table and so every section's checksum) means it changed since.
struct PackFingerprint {
  uint64_t size = 0;
  int64_t mtime_ns = 0;
  uint64_t device = 0, inode = 0;
  uint64_t header_checksum = 0;
  bool operator==(const PackFingerprint&) const = default;
};
Result<PackFingerprint> fingerprint_pack(const std::string& path);

// One section to replace, add or remove. A change whose (kind, id) the pack lacks is appended.
struct SectionChange {
  uint32_t kind = 0, id = 0;
  SectionShape shape;
  std::vector<std::byte> bytes;  // the raw (decoded) payload
  pack::Codec codec = pack::kCodecZstd;
  bool remove = false;
};

// Rewrites the pack `original` was opened from (original.path()). Refuses a pack of another
// version than the writer's (run `limner-bake upgrade` first) and one whose file no longer has
// the fingerprint `opened`; the new bytes must pass PackReader::validate before the rename.
Status rewrite_pack(const PackReader& original, const PackFingerprint& opened, std::span<const SectionChange> changes,
                    WriterOptions options = {});

}  // namespace limner
