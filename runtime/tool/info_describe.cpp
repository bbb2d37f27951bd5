// limner-play info's description of a pack (info_describe.h).
#include "info_describe.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "limner/pack_views.h"
#include "limner/view_section.h"

namespace limner::play {
namespace {

std::string hex64(uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016" PRIx64, v);
  return buf;
}

const char* codec_name(uint8_t c) {
  return c == pack::kCodecNone ? "none" : c == pack::kCodecZstd ? "zstd" : "unknown";
}

const char* element_name(uint8_t t) {
  static constexpr const char* kNames[] = {"bytes", "u8", "u16", "u32", "i16", "i32", "f32", "struct"};
  return t <= pack::kElemStruct ? kNames[t] : "unknown";
}

// Numbers for people: floats with 4 significant digits.

json features_json(uint64_t bits) {
  json names = json::array();
  if (bits & pack::kFeatureZstd) names.push_back("zstd");
  if (bits & pack::kFeatureAtlasGutter) names.push_back("atlas-gutter");
  if (bits & pack::kFeatureObjectMasks) names.push_back("object-masks");
  if (bits & pack::kFeatureObliqueTiling) names.push_back("oblique-tiling");
  if (bits & pack::kFeatureMetricLookup) names.push_back("metric-lookup");
  if (bits & pack::kFeatureVolumeOffset) names.push_back("volume-offset");
  if (bits & pack::kFeatureDerivedGradients) names.push_back("derived-gradients");
  if (uint64_t rest = bits & ~pack::kKnownFeatures) names.push_back("0x" + hex64(rest));
  return names;
}

json section_json(const pack::SectionEntry& e, size_t index) {
  json dims = json::array();
  for (int i = 0; i < e.rank && i < 4; ++i) dims.push_back(e.dims[i]);
  return json{{"index", index},
              {"kind", fourcc_string(e.kind)},
              {"id", e.id},
              {"codec", codec_name(e.codec)},
              {"element_type", element_name(e.element_type)},
              {"channels", e.channels},
              {"dims", dims},
              {"spacing", {e.spacing[0], e.spacing[1], e.spacing[2]}},
              {"value_range", {e.value_range[0], e.value_range[1]}},
              {"params", {e.params[0], e.params[1], e.params[2], e.params[3], e.params[4], e.params[5]}},
              {"offset", e.offset},
              {"stored_size", e.stored_size},
              {"raw_size", e.raw_size},
              {"checksum", hex64(e.checksum)}};
}

json cube_json(uint32_t index, uint32_t colours) {
  const pack::CubeFaces f = pack::cube_faces(index, colours);
  return json{{"index", index}, {"-x", f.neg_x}, {"+x", f.pos_x}, {"-y", f.neg_y},
              {"+y", f.pos_y},  {"-z", f.neg_z}, {"+z", f.pos_z}};
}

// Builds the whole description; fails only if a section needed for it cannot be decoded.

}  // namespace

Result<json> describe(const PackReader& reader) {
  const pack::FileHeader& h = reader.header();
  json out{{"path", reader.path()},
           {"format_version", std::to_string(h.version_major) + "." + std::to_string(h.version_minor)},
           {"version_major", h.version_major},
           {"version_minor", h.version_minor},
           {"file_size", h.file_size},
           {"header_size", h.header_size},
           {"entry_size", h.entry_size},
           {"section_count", h.section_count},
           {"table_offset", h.table_offset},
           {"required_features", features_json(h.required_features)},
           {"optional_features", features_json(h.optional_features)}};
  json sections = json::array();
  for (size_t i = 0; i < reader.sections().size(); ++i) sections.push_back(section_json(reader.sections()[i], i));
  out["sections"] = sections;

  // The views check what they read; a section that fails is described by its error.
  const ViewOptions unverified{.verify_checksum = false};  // info reads, validate verifies
  uint32_t colours = 2;
  if (reader.find(pack::kKindAtlas)) {
    if (auto atlas = read_atlas(reader, nullptr, unverified)) {
      out["atlas"] = {{"slot_size", atlas->slot_size}, {"sets", atlas->set_count},
                      {"colours", atlas->colours},     {"layers_per_set", atlas->layers_per_set},
                      {"gutter", atlas->gutter},       {"dims", atlas->dims}};
      colours = atlas->colours;
    } else {
      out["atlas"] = {{"error", atlas.error().message}};
    }
  }
  if (reader.find(pack::kKindTiling)) {
    if (auto tiling = read_tiling(reader, nullptr, unverified)) {  // cube indices and matching faces
      colours = tiling->colours;
      out["tiling"] = {{"dims", tiling->dims},
                       {"colours", colours},
                       {"cube_count", pack::cube_count(colours)},
                       {"seed", tiling->seed},
                       {"oblique", tiling->oblique},
                       {"metric_lookup", tiling->lookup_space == pack::kTilingMetricSpace},
                       {"faces_match", true}};
    } else {
      out["tiling"] = {{"error", tiling.error().message}};
    }
  }
  if (reader.find(pack::kKindViews)) {
    if (auto set = views::read_views(reader)) {
      json names = json::array();
      for (const auto& v : set->views) names.push_back(json{{"name", v.name}, {"mode", v.slice ? "slice" : "volume"}});
      out["views"] = names;
    } else {
      out["views_error"] = set.error().message;
    }
  }
  json cubes = json::array();
  for (uint32_t i = 0; i < pack::cube_count(colours); ++i) cubes.push_back(cube_json(i, colours));
  out["cube_faces"] = {{"colours", colours}, {"cubes", cubes}};

  if (reader.find(pack::kKindObjects)) {
    auto table = read_objects(reader, unverified);  // count 1..255, record stride, labels, finite fields
    if (!table) {
      out["objects_error"] = table.error().message;
    } else {
      json objects = json::array();
      for (uint32_t i = 0; i < table->count(); ++i) {
        const pack::ObjectParams o = (*table)[i];
        objects.push_back({{"label", o.label},
                           {"name", std::string(o.name)},
                           {"flags", o.flags},
                           {"visible", bool(o.flags & pack::kObjectVisible)},
                           {"by_value_range", bool(o.flags & pack::kObjectByValueRange)},
                           {"has_cubes", bool(o.flags & pack::kObjectHasCubes)},
                           {"value_range", {o.value_min, o.value_max}},
                           {"render_scale", o.render_scale},
                           {"ambient", o.ambient},
                           {"diffuse", o.diffuse},
                           {"opacity", o.opacity},
                           {"silhouette_rgb", {o.silhouette_rgb[0], o.silhouette_rgb[1], o.silhouette_rgb[2]}},
                           {"silhouette_strength", o.silhouette_strength},
                           {"atlas_set", o.atlas_set},
                           {"cube_size", o.cube_size},
                           {"opacity_tf", o.opacity_tf},
                           {"texture_source", o.texture_source},
                           {"input_hash", hex64(o.input_hash)}});
      }
      out["objects"] = objects;
      out["object_record_size"] = table->record_size();
    }
  }
  if (const auto* meta = reader.find(pack::kKindMeta)) {
    auto data = reader.read(*meta);
    if (!data) return std::move(data).error();
    const auto* p = reinterpret_cast<const char*>(data->data());
    json parsed = json::parse(p, p + data->size(), nullptr, false);
    if (parsed.is_discarded())
      out["meta_error"] = "META is not valid JSON";
    else
      out["meta"] = parsed;
  }
  return out;
}

}  // namespace limner::play
