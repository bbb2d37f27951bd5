// libFuzzer target: the baker's MASK decoder (decode_label_mask, baker/include/limner/pipeline.h)
// on any bytes. The first 3 bytes give the dense dims (1..32 each); the rest is the VDB stream.
// Whatever the input, the decoder returns labels or an error value: no crash, no UB.
#include <cstddef>
#include <cstdint>
#include <span>

#include "limner/pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const std::array<int64_t, 3> dims{1 + data[0] % 32, 1 + data[1] % 32, 1 + data[2] % 32};
  const std::span<const std::byte> stream(reinterpret_cast<const std::byte*>(data + 3), size - 3);
  auto labels = limner::decode_label_mask(stream, dims);
  if (labels.ok() && labels->size() != size_t(dims[0] * dims[1] * dims[2])) __builtin_trap();
  return 0;
}
