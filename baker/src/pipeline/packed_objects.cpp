// The cube sets of an existing pack by object name, for rebake reuse and cubes_from.
#include <cstring>
#include <optional>

#include "limner/pack.h"
#include "limner/pack_views.h"
#include "pipeline_internal.h"

namespace limner::detail {

Result<std::map<std::string, PackedObject>> read_packed_objects(const std::string& path) {
  auto reader = PackReader::open(path);
  if (!reader.ok()) return reader.error();
  auto named = [&](const Error& e) { return make_error(e.code, path + ": " + e.message); };
  if (!reader->find(pack::kKindObjects)) return make_error(Errc::not_found, path + ": the pack has no OBJS section");
  auto objects = read_objects(*reader);  // the format's view: record stride, count, labels
  if (!objects.ok()) return named(objects.error());
  std::optional<AtlasView> atlas;
  if (reader->find(pack::kKindAtlas)) {
    auto a = read_atlas(*reader, &*objects);  // params and every object's set and cube size
    if (!a.ok()) return named(a.error());
    atlas = std::move(*a);
  }
  std::map<std::string, PackedObject> out;
  for (uint32_t i = 0; i < objects->count(); ++i) {
    PackedObject po;
    po.params = (*objects)[i];
    const std::string name(po.params.name);
    if (po.params.flags & pack::kObjectHasCubes) {
      if (!atlas) return make_error(Errc::corrupt, path + ": object \"" + name + "\" has cubes but there is no ATLS");
      auto block = extract_atlas_set(atlas->texels(), atlas->dims, int(atlas->slot_size), int(atlas->colours),
                                     int(po.params.atlas_set), int(po.params.cube_size), int(atlas->gutter));
      if (!block.ok())
        return make_error(block.error().code, path + ": object \"" + name + "\": " + block.error().message);
      po.cubes = std::move(*block);
    }
    out.emplace(name, std::move(po));
  }
  return out;
}

}  // namespace limner::detail
