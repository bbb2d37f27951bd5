// Recomputing a pack's checksums after a patch, for the format tests, make_golden and the pack
// fuzzer: so that a patched field reaches the structural checks behind the checksums.
// Header-only and without gtest, so the fuzz target can include it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "limner/pack.h"
#include "limner/pack_format.h"

namespace limner::test {

enum class Reseal {
  header_and_table,  // a patched section payload still fails its own checksum
  everything,        // also every section whose bytes lie inside the file
};

// Returns false (and changes nothing) when the bytes are shorter than a header.
inline bool reseal(std::vector<std::byte>& b, Reseal what = Reseal::header_and_table) {
  if (b.size() < sizeof(pack::FileHeader)) return false;
  pack::FileHeader h;
  std::memcpy(&h, b.data(), sizeof(h));
  const uint64_t n = b.size();
  const uint64_t table = uint64_t(h.section_count) * h.entry_size;
  if (h.table_offset <= n && table <= n - h.table_offset) {
    if (what == Reseal::everything && h.entry_size >= sizeof(pack::SectionEntry))
      for (uint64_t i = 0; i < h.section_count; ++i) {
        pack::SectionEntry e;
        std::byte* at = b.data() + h.table_offset + i * h.entry_size;
        std::memcpy(&e, at, sizeof(e));
        if (e.offset <= n && e.stored_size <= n - e.offset) {
          e.checksum = xxhash64(b.data() + e.offset, e.stored_size);
          std::memcpy(at, &e, sizeof(e));
        }
      }
    h.table_checksum = xxhash64(b.data() + h.table_offset, table);
  }
  std::memcpy(b.data(), &h, sizeof(h));  // the header checksum covers the table checksum
  std::vector<std::byte> covered(b.begin(), b.begin() + 120);
  if (h.header_size > 128 && h.header_size <= n)
    covered.insert(covered.end(), b.begin() + 128, b.begin() + h.header_size);
  h.header_checksum = xxhash64(covered.data(), covered.size());
  std::memcpy(b.data(), &h, sizeof(h));
  return true;
}

// A fuzz input as it came, then (when it is long enough) resealed, so that mutations also reach
// the checks behind the checksums: `exercise(bytes, size)` runs on both.
template <class Exercise>
void fuzz_as_is_and_resealed(const uint8_t* data, size_t size, Exercise&& exercise) {
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  exercise(bytes, size);
  std::vector<std::byte> copy(bytes, bytes + size);
  if (reseal(copy, Reseal::everything)) exercise(copy.data(), copy.size());
}

}  // namespace limner::test
