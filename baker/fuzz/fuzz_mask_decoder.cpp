// libFuzzer target: the baker's MASK codec (encode_object_masks / decode_object_masks,
// format/mask/include/limner/mask_codec.h), structure-aware. The input describes an object volume: 3
// bytes of dims (1..24 each), 1 byte of object count (1..6), 3 bytes of spacing, then one byte
// per voxel (object = byte % (count + 1)). Invariants: the stream decodes to exactly those
// objects; decoding it against a different object list (a label changed, an object dropped)
// gives an error or labels, never a crash.
//
// Random bytes are deliberately not handed to OpenVDB's own parser: OpenVDB 10 is not memory-safe
// on a corrupt stream (an uninitialised leaf buffer freed after a failed read, found within 3
// inputs by the first version of this target). The baker decodes MASK only from sections whose
// xxHash64 matched (`upgrade` validates the whole pack first), so a stream it decodes is one a
// writer produced.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "limner/mask_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 7) return 0;
  const std::array<int64_t, 3> dims{1 + data[0] % 12, 1 + data[1] % 12, 1 + data[2] % 12};
  const uint16_t count = uint16_t(1 + data[3] % 6);
  const std::array<float, 3> spacing{0.25f + float(data[4] % 16) / 4, 0.25f + float(data[5] % 16) / 4,
                                     0.25f + float(data[6] % 16) / 4};
  const size_t voxels = size_t(dims[0] * dims[1] * dims[2]);
  std::vector<uint16_t> object_of_voxel(voxels, 0);
  for (size_t i = 0; i < voxels && 7 + i < size; ++i) object_of_voxel[i] = uint16_t(data[7 + i] % (count + 1));
  std::vector<limner::MaskObject> objects;
  for (uint16_t o = 0; o < count; ++o) objects.push_back({o % 2 ? "twin" : "object", uint32_t(10 + o)});
  auto stream = limner::encode_object_masks(dims, object_of_voxel, objects, spacing);
  if (!stream.ok()) __builtin_trap();  // every such volume is encodable
  auto decoded = limner::decode_object_masks(*stream, dims, objects);
  if (!decoded.ok() || *decoded != object_of_voxel) __builtin_trap();
  // Against another object list: errors are fine, crashes are not.
  std::vector<limner::MaskObject> changed = objects;
  changed[size % changed.size()].label += 100;
  (void)limner::decode_object_masks(*stream, dims, changed);
  changed.pop_back();
  (void)limner::decode_object_masks(*stream, dims, changed);
  return 0;
}
