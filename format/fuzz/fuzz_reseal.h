// For the fuzz targets: recomputes the checksums an input claims to have, where its fields let us
// find the bytes, so mutations reach the structural and payload checks behind the checksums.
#pragma once

#include <cstring>
#include <vector>

#include "limner/pack.h"

namespace limner::fuzz {

inline bool reseal(std::vector<std::byte>& b) {
  using pack::FileHeader;
  using pack::SectionEntry;
  if (b.size() < sizeof(FileHeader)) return false;
  FileHeader h;
  std::memcpy(&h, b.data(), sizeof(h));
  const uint64_t n = b.size();
  const uint64_t table = uint64_t(h.section_count) * h.entry_size;
  if (h.entry_size >= sizeof(SectionEntry) && h.table_offset <= n && table <= n - h.table_offset) {
    for (uint64_t i = 0; i < h.section_count; ++i) {
      SectionEntry e;
      std::byte* at = b.data() + h.table_offset + i * h.entry_size;
      std::memcpy(&e, at, sizeof(e));
      if (e.offset <= n && e.stored_size <= n - e.offset) {
        e.checksum = xxhash64(b.data() + e.offset, e.stored_size);
        std::memcpy(at, &e, sizeof(e));
      }
    }
    h.table_checksum = xxhash64(b.data() + h.table_offset, table);
  }
  std::memcpy(b.data(), &h, sizeof(h));
  std::vector<std::byte> covered(b.begin(), b.begin() + 120);
  if (h.header_size > 128 && h.header_size <= n) covered.insert(covered.end(), b.begin() + 128, b.begin() + h.header_size);
  h.header_checksum = xxhash64(covered.data(), covered.size());
  std::memcpy(b.data(), &h, sizeof(h));
  return true;
}

}  // namespace limner::fuzz
