// The cube sets of an existing pack by object name, for rebake reuse and cubes_from.
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "limner/pack.h"
#include "limner/pack_views.h"
#include "pipeline_internal.h"

namespace limner::detail {

namespace {

// Each object's texture source as META records it ("example", "guided", "scan"); none for packs
// that predate it or whose META does not parse: the reuse then falls back on the render scale.
std::map<std::string, std::string> texture_sources(const PackReader& reader) {
  std::map<std::string, std::string> out;
  const pack::SectionEntry* meta = reader.find(pack::kKindMeta);
  if (!meta) return out;
  auto bytes = reader.read(*meta, true);
  if (!bytes) return out;
  const char* text = reinterpret_cast<const char*>(bytes->data());
  const nlohmann::json j = nlohmann::json::parse(text, text + bytes->size(), nullptr, false);
  if (j.is_discarded() || !j.contains("objects") || !j["objects"].is_array()) return out;
  for (const auto& o : j["objects"])
    if (o.is_object() && o.contains("name") && o["name"].is_string() && o.contains("texture_source") &&
        o["texture_source"].is_string())
      out[o["name"].get<std::string>()] = o["texture_source"].get<std::string>();
  return out;
}

}  // namespace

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
  const std::map<std::string, std::string> sources = texture_sources(*reader);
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
    if (auto it = sources.find(name); it != sources.end()) po.texture_source = it->second;
    out.emplace(name, std::move(po));
  }
  return out;
}

}  // namespace limner::detail
