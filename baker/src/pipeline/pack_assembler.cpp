// The pack's sections, one function each, in the order of kSections (SPEC.md has the contract of
// each). A new section is one member function and one row of kSections.
#include "pack_assembler.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <iterator>
#include <limits>

#include "limner/boundary_field.h"
#include "limner/pack_gpu.h"
#include "limner/pipeline.h"

namespace limner::detail {

using nlohmann::json;

// The player derives GRAD from SVOL at load (format/SPEC.md "GRAD"): stored, it was most of a
// pack's bytes, and a GPU derives it in one pass (docs/format.md).
constexpr pack::VolumeGradients kGradients = pack::kGradientsDerived;

// Each section's function and its share of the write's progress bar (BNDY's come from its passes).
const PackAssembler::Section PackAssembler::kSections[] = {
    {&PackAssembler::add_volume, 1},   {&PackAssembler::add_gpu_ready, 1}, {&PackAssembler::add_mask, 2},
    {&PackAssembler::add_boundary, 0}, {&PackAssembler::add_tiling, 1},    {&PackAssembler::add_atlas, 1},
    {&PackAssembler::add_objects, 1},  {&PackAssembler::add_opacity, 1},   {&PackAssembler::add_views, 1},
};

PackAssembler::PackAssembler(const PackParts& parts, BakeReport& report, StageDone stage_done, Progress* progress)
    : parts_(parts), report_(report), stage_done_(std::move(stage_done)), progress_(progress) {}

int64_t PackAssembler::progress_units() {
  int64_t units = BoundaryFieldOptions{}.steps();
  for (const Section& section : kSections) units += section.progress_units;
  return units;
}

Status PackAssembler::add_sections() {
  for (const Section& section : kSections) {
    if (Status s = (this->*section.add)(); !s.ok()) return s;
    if (progress_) progress_->advance(section.progress_units);
  }
  return {};
}

SectionShape PackAssembler::volume_shape(uint8_t element_type, uint8_t channels) const {
  const VolumeGrid& g = parts_.in.volume.grid;
  SectionShape s;
  s.element_type = element_type, s.channels = channels, s.rank = 3;
  for (size_t a = 0; a < 3; ++a) s.dims[a] = uint32_t(g.dims[a]), s.spacing[a] = g.spacing[a];
  return s;
}

Status PackAssembler::add_volume() {
  EncodedVolume ev = encode_volume(parts_.in.volume.data);
  if (parts_.release_scan) std::vector<float>().swap(*parts_.release_scan);
  SectionShape s = volume_shape(ev.element_type);
  s.value_range[0] = ev.min, s.value_range[1] = ev.max;
  s.params[pack::kVolumeValueOffset] = uint32_t(ev.offset);
  s.params[pack::kVolumeGradients] = kGradients;
  report_.volume_bytes = ev.bytes.size();
  if (Status st = add(pack::kKindVolume, s, ev.bytes, parts_.recipe.settings.compression); !st.ok()) return st;
  const VolumeGrid& g = parts_.in.volume.grid;
  stored_volume_bytes_ = std::move(ev.bytes);  // until add_gpu_ready has made the bricks from it
  stored_volume_ = StoredVolume{{uint32_t(g.dims[0]), uint32_t(g.dims[1]), uint32_t(g.dims[2])},
                                g.spacing,
                                ev.element_type,
                                ev.min,
                                ev.max,
                                stored_volume_bytes_,
                                ev.offset};
  return {};
}

Status PackAssembler::add_gpu_ready() {
  const auto t = SteadyClock::now();
  const std::vector<uint8_t> labels(parts_.in.object_of_voxel.begin(), parts_.in.object_of_voxel.end());
  if (Status st = add_gpu_sections(writer_, stored_volume_, labels, parts_.recipe.settings.compression, kGradients);
      !st.ok())
    return st;
  std::vector<std::byte>().swap(stored_volume_bytes_);  // the scan's bytes are in the writer now
  stored_volume_.bytes = {};
  stage_done_("gpu sections", t);
  return {};
}

Status PackAssembler::add_mask() {
  const Inputs& in = parts_.in;
  if (in.object_of_voxel.empty()) return {};
  auto vdb = encode_object_masks(in.volume.grid.dims, in.object_of_voxel, mask_objects(parts_.tables.records),
                                 in.volume.grid.spacing);
  if (!vdb.ok()) return vdb.error();
  return add(pack::kKindMask, volume_shape(pack::kElemBytes), *vdb, parts_.recipe.settings.compression);
}

Status PackAssembler::add_boundary() {
  const Inputs& in = parts_.in;
  // The field's object channel is 8-bit: larger packs go without smooth outlines.
  if (in.object_of_voxel.empty() || parts_.work.size() > 255) return {};
  const auto t = SteadyClock::now();
  const std::vector<uint8_t> objects(in.object_of_voxel.begin(), in.object_of_voxel.end());
  const auto& d = in.volume.grid.dims;
  BoundaryFieldOptions options;
  if (progress_) options.step_done = [this] { progress_->advance(1); };
  const BoundaryFieldResult field =
      make_boundary_field({uint32_t(d[0]), uint32_t(d[1]), uint32_t(d[2])}, objects, options);
  SectionShape s = volume_shape(pack::kElemU8, 2);
  s.value_range[0] = 0;
  s.value_range[1] = float(*std::max_element(objects.begin(), objects.end()));
  s.params[pack::kBoundarySigmaMilli] = uint32_t(std::lround(options.sigma * 1000));
  if (Status st =
          add(pack::kKindBoundary, s, std::as_bytes(std::span(field.texels)), parts_.recipe.settings.compression);
      !st.ok())
    return st;
  stage_done_("outline", t);
  return {};
}

Status PackAssembler::add_tiling() {
  const SharedTiling& t = parts_.tiling;
  SectionShape s;
  s.element_type = pack::kElemU8, s.rank = 3;
  const float cell_mm = lookup_unit_mm(parts_.in.volume.grid) * t.cell_voxels;  // cells are cubes in mm
  for (size_t a = 0; a < 3; ++a) s.dims[a] = t.dims[a], s.spacing[a] = cell_mm;
  s.params[pack::kTilingColours] = uint32_t(t.colours);
  s.params[pack::kTilingSeed] = uint32_t(t.seed);
  s.params[pack::kTilingOrientation] = t.oblique ? pack::kTilingOblique : pack::kTilingAxisAligned;
  s.params[pack::kTilingSpace] = pack::kTilingMetricSpace;
  return add(pack::kKindTiling, s, std::as_bytes(std::span(t.cells)), parts_.recipe.settings.compression);
}

Status PackAssembler::add_atlas() {
  const SharedTiling& t = parts_.tiling;
  std::vector<const CubeBlock*> blocks;
  for (const ObjectWork& w : parts_.work) blocks.push_back(&w.cubes), report_.atlas_bytes += w.cubes.rgba.size();
  auto atlas = assemble_atlas(blocks, t.slot, kAtlasGutter);
  if (!atlas.ok()) return atlas.error();
  const std::array<uint32_t, 3> dims = atlas_dims(int(blocks.size()), t.slot, t.colours);
  SectionShape s;
  s.element_type = pack::kElemU8, s.channels = 4, s.rank = 3;
  for (size_t a = 0; a < 3; ++a) s.dims[a] = dims[a];
  s.params[pack::kAtlasSlotSize] = uint32_t(t.slot);
  s.params[pack::kAtlasSetCount] = uint32_t(blocks.size());
  s.params[pack::kAtlasColours] = uint32_t(t.colours);
  s.params[pack::kAtlasLayersPerSet] = pack::atlas_layers(uint32_t(t.colours));
  s.params[pack::kAtlasGutter] = uint32_t(kAtlasGutter);
  return add(pack::kKindAtlas, s, std::as_bytes(std::span(*atlas)), parts_.recipe.settings.compression);
}

Status PackAssembler::add_objects() {
  const auto& records = parts_.tables.records;
  SectionShape s;
  s.element_type = pack::kElemStruct, s.rank = 1;
  s.dims[0] = uint32_t(records.size());
  return add(pack::kKindObjects, s, std::as_bytes(std::span(records)), pack::kCodecNone);
}

Status PackAssembler::add_opacity() {
  const ObjectTables& t = parts_.tables;
  SectionShape s;
  s.element_type = pack::kElemF32, s.rank = 2;
  s.dims[0] = uint32_t(t.entries), s.dims[1] = uint32_t(t.records.size());
  s.value_range[0] = parts_.in.vmin, s.value_range[1] = parts_.in.vmax;
  return add(pack::kKindOpacity, s, std::as_bytes(std::span(t.opacity)), parts_.recipe.settings.compression);
}

namespace {

std::string input_role(const Recipe& recipe, const std::string& f) {
  if (f == recipe.volume) return "volume";
  if (f == recipe.labels) return "labels";
  std::string role = "example";
  for (const ObjectSpec& o : recipe.objects) {
    if (f == o.sample.volume) role = "sample_volume";
    if (f == o.sample.labels) role = "sample_labels";
    if (f == o.cubes_from_pack) role = "cubes_from";
    if (o.example && f == o.example->mask) role = "example_mask";
  }
  return role;
}

json object_meta(const ObjectSpec& o, const ObjectWork& w, size_t index) {
  const ObjectReport& r = w.report;
  json j = {{"name", o.name},
            {"label", r.label},
            {"source_labels", o.labels},
            {"input_hash", hex64(r.input_hash)},
            {"source", r.source},
            {"reused", r.source == "reused"},
            {"atlas_set", index},
            {"cube_size", w.cubes.cube_size},
            {"region_voxels", r.region_voxels},
            {"seconds", r.seconds},
            {"seconds_by_step",
             {{"example", r.example_seconds},
              {"select", r.select_seconds},
              {"transfer", r.transfer_seconds},
              {"cubes", r.cubes_seconds}}}};
  if (r.source == "baked") {
    if (r.sample.voxel_count() > 0)  // none where the example alone made the texture
      j["sample"] = {{"volume", w.sample_volume},
                     {"box",
                      {r.sample.origin[0], r.sample.origin[1], r.sample.origin[2], r.sample.size[0], r.sample.size[1],
                       r.sample.size[2]}}};
    j["colour_transfer_clusters"] = w.transfer_clusters;
    j["texture_contrast"] = r.texture_contrast;
    if (r.texture_source != "scan") {
      j["example_pixel_mm"] = r.example_pixel_mm;
      j["example_working_factor"] = r.example_factor;
      j["seconds_by_step"]["solid"] = r.solid_seconds;
    }
  }
  if (!r.texture_source.empty()) j["texture_source"] = r.texture_source;  // a reused object's too
  j["render_scale"] = r.render_scale;
  if (!o.cubes_from_pack.empty()) j["cubes_from"] = o.cubes_from_pack + "#" + o.cubes_from_name;
  return j;
}

}  // namespace

Status PackAssembler::add_meta() {
  const Recipe& recipe = parts_.recipe;
  const Inputs& in = parts_.in;
  json meta;
  meta["tool"] = "limner-bake";
  meta["tool_version"] = LIMNER_VERSION_STRING;
  meta["format_version"] = std::to_string(pack::kVersionMajor) + "." + std::to_string(pack::kVersionMinor);
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  meta["created_utc"] = stamp;
  meta["recipe_path"] = recipe.path;
  meta["recipe"] = json::parse(recipe.canonical_json);
  json inputs = json::array();
  for (const auto& [f, h] : in.file_hashes)
    inputs.push_back({{"role", input_role(recipe, f)}, {"path", f}, {"xxh64", hex64(h)}});
  meta["inputs"] = inputs;
  meta["volume"] = {{"dims", in.volume.grid.dims},
                    {"spacing", in.volume.grid.spacing},
                    {"affine", in.volume.grid.affine},
                    {"stored_type", voxel_type_name(in.volume.stored_type)},
                    {"level", in.level}};  // the source's voxels per pack voxel on each axis (--max-dim)
  const SharedTiling& t = parts_.tiling;
  meta["tiling"] = {{"dims", t.dims},
                    {"colours", t.colours},
                    {"seed", t.seed},
                    {"cell_voxels", t.cell_voxels},
                    {"oblique", t.oblique}};
  json objs = json::array();
  for (size_t i = 0; i < parts_.work.size(); ++i) objs.push_back(object_meta(recipe.objects[i], parts_.work[i], i));
  meta["objects"] = objs;
  json timings = json::object();
  for (const auto& [name, s] : report_.stage_seconds) timings[name] = s;
  meta["timings_s"] = timings;
  return writer_.add_json(pack::kKindMeta, 0, meta.dump(2), recipe.settings.compression);
}

Status PackAssembler::add_views() {
  const CarriedViews& v = parts_.views;
  if (v.stored_entry) return writer_.add_stored(*v.stored_entry, v.stored_bytes);
  if (v.json.empty()) return {};
  return writer_.add_json(pack::kKindViews, 0, v.json, pack::kCodecZstd);
}

}  // namespace limner::detail
