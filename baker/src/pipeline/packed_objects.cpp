// The cube sets of an existing pack by object name, for rebake reuse and cubes_from.
#include <cstring>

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

}  // namespace limner::detail
