// The fixtures' MASK section: the baker's 1.2 per-object level sets of a dense object volume.
#include "fixture.h"
#include "limner/mask_codec.h"

#include <stdexcept>

namespace limner::test {

std::vector<std::byte> mask_stream(const std::vector<uint8_t>& object_of_voxel, const std::array<uint32_t, 3>& dims,
                                   const std::vector<pack::ObjectParams>& objects,
                                   const std::array<float, 3>& spacing) {
  const std::vector<uint16_t> index(object_of_voxel.begin(), object_of_voxel.end());
  auto bytes = encode_object_masks({dims[0], dims[1], dims[2]}, index, mask_objects(objects), spacing);
  if (!bytes) throw std::runtime_error("fixture mask: " + bytes.error().message);
  return std::move(*bytes);
}

}  // namespace limner::test
