// Pack pieces of the bake: the SVOL encoding, reading the cube sets of an existing pack (rebake
// reuse, cubes_from).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "limner/boundary_field.h"
#include "limner/pack.h"
#include "pipeline_internal.h"

namespace limner::detail {

Result<std::map<std::string, PackedObject>> read_packed_objects(const std::string& path) {
  auto reader = PackReader::open(path);
  if (!reader.ok()) return reader.error();
  const pack::SectionEntry* objs = reader->find(pack::kKindObjects);
  const pack::SectionEntry* atls = reader->find(pack::kKindAtlas);
  if (!objs) return make_error(Errc::not_found, path + ": the pack has no OBJS section");
  auto objects = reader->read(*objs, true);
  if (!objects.ok()) return objects.error();
  std::map<std::string, PackedObject> out;
  const size_t count = objs->dims[0];
  if (count == 0) return out;
  const size_t record = objects->size() / count;
  if (record < sizeof(pack::ObjectParams)) return make_error(Errc::corrupt, path + ": OBJS records too small");
  SectionData atlas;
  if (atls) {
    auto a = reader->read(*atls, true);
    if (!a.ok()) return a.error();
    atlas = std::move(*a);
  }
  for (size_t i = 0; i < count; ++i) {
    PackedObject po;
    std::memcpy(&po.params, objects->bytes().data() + i * record, sizeof(pack::ObjectParams));
    po.params.name[sizeof(po.params.name) - 1] = 0;
    const std::string name(po.params.name);
    if (po.params.flags & pack::kObjectHasCubes) {
      if (!atls) return make_error(Errc::corrupt, path + ": object \"" + name + "\" has cubes but there is no ATLS");
      auto block = extract_atlas_set(
          std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(atlas.data()), atlas.size()),
          {atls->dims[0], atls->dims[1], atls->dims[2]}, int(atls->params[pack::kAtlasSlotSize]),
          int(atls->params[pack::kAtlasColours]), int(po.params.atlas_set), int(po.params.cube_size),
          int(atls->params[pack::kAtlasGutter]));
      if (!block.ok()) return make_error(block.error().code, path + ": object \"" + name + "\": " + block.error().message);
      po.cubes = std::move(*block);
    }
    out.emplace(name, std::move(po));
  }
  return out;
}

EncodedVolume encode_volume(const Volume& volume) {
  EncodedVolume e;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  bool integral = true;
  for (float v : volume.data) {
    lo = std::min(lo, v), hi = std::max(hi, v);
    integral = integral && v == std::nearbyint(v);
  }
  if (volume.data.empty()) lo = hi = 0;
  e.min = lo, e.max = hi;
  const size_t n = volume.data.size();
  if (integral && lo >= 0 && hi <= 255) {
    e.element_type = pack::kElemU8;
    e.bytes.resize(n);
    for (size_t i = 0; i < n; ++i) e.bytes[i] = std::byte(uint8_t(volume.data[i]));
  } else if (integral && lo >= 0 && hi <= 65535) {
    e.element_type = pack::kElemU16;
    e.bytes.resize(n * 2);
    for (size_t i = 0; i < n; ++i) {
      const uint16_t v = uint16_t(volume.data[i]);
      std::memcpy(e.bytes.data() + 2 * i, &v, 2);
    }
  } else {
    e.element_type = pack::kElemF32;
    e.bytes.resize(n * 4);
    std::memcpy(e.bytes.data(), volume.data.data(), n * 4);
  }
  return e;
}

Status add_boundary_field(PackWriter& writer, const std::array<int64_t, 3>& dims, const std::array<float, 3>& spacing,
                          const std::vector<uint16_t>& object_of_voxel, size_t object_count, pack::Codec codec) {
  if (object_count > 255 || object_of_voxel.empty()) return {};
  const std::vector<uint8_t> objects(object_of_voxel.begin(), object_of_voxel.end());
  const std::array<uint32_t, 3> d{uint32_t(dims[0]), uint32_t(dims[1]), uint32_t(dims[2])};
  const BoundaryFieldOptions options;
  const BoundaryFieldResult field = make_boundary_field(d, objects, options);
  SectionShape s;
  s.element_type = pack::kElemU8, s.channels = 2, s.rank = 3;
  for (size_t a = 0; a < 3; ++a) s.dims[a] = d[a], s.spacing[a] = spacing[a];
  s.value_range[0] = 0;
  s.value_range[1] = float(*std::max_element(objects.begin(), objects.end()));
  s.params[pack::kBoundarySigmaMilli] = uint32_t(std::lround(options.sigma * 1000));
  return writer.add(pack::kKindBoundary, 0, s, std::as_bytes(std::span(field.texels)), codec);
}

}  // namespace limner::detail
