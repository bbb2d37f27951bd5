// libFuzzer target: any bytes through open_memory, every section's read/verify, and validate.
// Whatever the input, the reader must return error values: no crash, no UB, no leak.
// Each input is tried twice: as is, and "resealed" (the header, table and section checksums
// recomputed) so mutations reach the structural and payload checks behind the checksums.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "limner/pack.h"
#include "reseal.h"  // tests/format

namespace {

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  limner::test::fuzz_as_is_and_resealed(data, size, exercise);
  return 0;
}
