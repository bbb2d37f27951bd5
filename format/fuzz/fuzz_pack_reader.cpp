// libFuzzer target: any bytes through open_memory, every section's read/verify, and validate.
// Whatever the input, the reader must return error values: no crash, no UB, no leak.
// Each input is tried twice: as is, and "resealed" (the header, table and section checksums
// recomputed) so mutations reach the structural and payload checks behind the checksums.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "limner/pack.h"

namespace {

using limner::pack::FileHeader;
using limner::pack::SectionEntry;

// A zstd frame can legitimately expand ~30000x; cap what one input may make us allocate so the
// fuzzer's memory limit measures the reader, not the input's claim.
constexpr uint64_t kMaxDecodedBytes = 64ull << 20;

void exercise(const std::byte* data, size_t size) {
  auto reader = limner::PackReader::open_memory({data, size});
  if (!reader) return;
  uint64_t decoded = 0;
  for (const auto& section : reader->sections()) {
    (void)reader->verify(section);
    (void)reader->raw_view(section);
    (void)limner::fourcc_string(section.kind);
    if (section.raw_size > kMaxDecodedBytes - decoded) continue;
    decoded += section.raw_size;
    auto bytes = reader->read(section);
    if (bytes && bytes->size() != section.raw_size) __builtin_trap();
  }
  if (decoded <= kMaxDecodedBytes / 2) (void)reader->validate();
}

// Recomputes the checksums the input claims to have, where its fields let us find the bytes.
bool reseal(std::vector<std::byte>& b) {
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
        e.checksum = limner::xxhash64(b.data() + e.offset, e.stored_size);
        std::memcpy(at, &e, sizeof(e));
      }
    }
    h.table_checksum = limner::xxhash64(b.data() + h.table_offset, table);
  }
  std::memcpy(b.data(), &h, sizeof(h));
  std::vector<std::byte> covered(b.begin(), b.begin() + 120);
  if (h.header_size > 128 && h.header_size <= n) covered.insert(covered.end(), b.begin() + 128, b.begin() + h.header_size);
  h.header_checksum = limner::xxhash64(covered.data(), covered.size());
  std::memcpy(b.data(), &h, sizeof(h));
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  exercise(reinterpret_cast<const std::byte*>(data), size);
  std::vector<std::byte> copy(reinterpret_cast<const std::byte*>(data), reinterpret_cast<const std::byte*>(data) + size);
  if (reseal(copy)) exercise(copy.data(), copy.size());
  return 0;
}
