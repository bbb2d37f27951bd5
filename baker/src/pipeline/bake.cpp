// The bake: load and check inputs, select samples, colour transfer + cube synthesis per object
// (objects in parallel), one shared tiling, then the pack, written atomically.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cstring>
#include <ctime>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <unistd.h>

#include "limner/color_transfer.h"
#include "limner/cubes.h"
#include "limner/pack.h"
#include "limner/pipeline.h"
#include "limner/progress.h"
#include "limner/tiling.h"
#include "pipeline_internal.h"
#include "small_helpers.h"

namespace limner {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
using detail::Inputs;
using detail::ObjectWork;
using detail::object_tag;
// Every atlas slot keeps a 1-texel gutter of the tiling neighbours' texels (SPEC.md ATLS).
constexpr int kGutter = 1;

Error cancelled() { return make_error(Errc::cancelled, "bake interrupted; no pack was written"); }

}  // namespace


Result<uint64_t> hash_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return make_error(Errc::io_error, path + ": cannot read");
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return make_error(Errc::io_error, path + ": read error");
  return xxhash64(bytes.data(), bytes.size());
}

Result<BakeReport> bake(const Recipe& recipe, const BakeOptions& options) {
  BakeReport report;
  const auto t_all = Clock::now();
  auto is_cancelled = [&] { return options.cancel && options.cancel->load(); };
  const bool tty = isatty(2) != 0;
  auto stage_done = [&](const char* name, Clock::time_point t) {
    const double s = seconds_since(t);
    report.stage_seconds.emplace_back(name, s);
    if (!options.quiet) std::fprintf(stderr, "bake: %-8s %7.2f s\n", name, s);
  };
  if (options.out.empty()) return make_error(Errc::invalid_argument, "bake: no output path");
  std::error_code ec;
  const bool out_exists = fs::exists(options.out, ec);
  if (out_exists && !options.force)
    return make_error(Errc::invalid_argument, options.out + ": exists; pass --force to overwrite it");
  if (recipe.objects.empty()) return make_error(Errc::bad_input, "recipe has no objects");

  // 1. inputs
  auto t = Clock::now();
  Inputs in;
  if (auto s = detail::load_inputs(recipe, in); !s.ok()) return s.error();
  if (auto s = detail::hash_inputs(recipe, in); !s.ok()) return s.error();
  stage_done("load", t);
  if (is_cancelled()) return cancelled();

  // 2. reuse sources
  t = Clock::now();
  const size_t n = recipe.objects.size();
  std::vector<ObjectWork> work(n);
  std::map<std::string, uint64_t> old_hash;  // for the report
  std::map<std::string, detail::PackedObject> previous;
  const std::string reuse_path = !options.reuse.empty() ? options.reuse : out_exists ? options.out : "";
  if (!reuse_path.empty()) {
    auto prev = detail::read_packed_objects(reuse_path);
    if (prev.ok()) previous = std::move(*prev);
    else if (!options.reuse.empty()) return make_error(prev.error().code, "--reuse: " + prev.error().message);
    else if (!options.quiet) std::fprintf(stderr, "bake: not reusing %s: %s\n", reuse_path.c_str(), prev.error().message.c_str());
  }
  std::map<std::string, std::map<std::string, detail::PackedObject>> texture_packs;
  std::vector<bool> needs_bake(n, false);
  for (size_t i = 0; i < n; ++i) {
    const ObjectSpec& o = recipe.objects[i];
    ObjectWork& w = work[i];
    w.report.name = o.name;
    w.report.label = uint32_t(i + 1);
    w.report.input_hash = detail::object_input_hash(recipe, o, in);
    if (!o.cubes_from_pack.empty()) {
      auto it = texture_packs.find(o.cubes_from_pack);
      if (it == texture_packs.end()) {
        auto tp = detail::read_packed_objects(o.cubes_from_pack);
        if (!tp.ok()) return make_error(tp.error().code, object_tag(recipe, i) + ".cubes_from: " + tp.error().message);
        it = texture_packs.emplace(o.cubes_from_pack, std::move(*tp)).first;
      }
      auto src = it->second.find(o.cubes_from_name);
      if (src == it->second.end() || !(src->second.params.flags & pack::kObjectHasCubes)) {
        std::string names;
        for (const auto& [name, po] : it->second)
          if (po.params.flags & pack::kObjectHasCubes) names += (names.empty() ? "" : ", ") + name;
        return make_error(Errc::not_found, object_tag(recipe, i) + ".cubes_from: " + o.cubes_from_pack +
                                               " has no object \"" + o.cubes_from_name + "\" with cubes (it has: " + names + ")");
      }
      if (src->second.cubes.colours != recipe.settings.colours)
        return make_error(Errc::bad_input, object_tag(recipe, i) + ".cubes_from: \"" + o.cubes_from_name + "\" has " +
                                               std::to_string(src->second.cubes.colours) + " colours per axis; this pack's " +
                                               "tiling (settings.colours) has " + std::to_string(recipe.settings.colours));
      w.cubes = src->second.cubes;
      w.report.source = "cubes_from";
      continue;
    }
    auto old = previous.find(o.name);
    if (old != previous.end() && (old->second.params.flags & pack::kObjectHasCubes) &&
        old->second.params.input_hash == w.report.input_hash && old->second.cubes.colours == recipe.settings.colours) {
      w.cubes = old->second.cubes;
      w.report.source = "reused";
      continue;
    }
    needs_bake[i] = true;
  }
  stage_done("reuse", t);

  // 3. samples, colour transfer, cubes: objects in parallel
  t = Clock::now();
  std::vector<Error> errors(n);
  int64_t to_bake = 0;
  for (bool b : needs_bake) to_bake += b;
  {
    Progress bar("cubes", to_bake, options.progress && !options.quiet && tty);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(size_t(0), n, [&](size_t i) {
        if (!needs_bake[i]) return;
        if (is_cancelled()) {
          errors[i] = cancelled();
          return;
        }
        const auto t_obj = Clock::now();
        if (auto s = detail::bake_object(recipe, i, in, work[i]); !s.ok()) errors[i] = s.error();
        work[i].report.seconds = seconds_since(t_obj);
        bar.advance(1);
      }, tbb::simple_partitioner());
    });
  }
  if (is_cancelled()) return cancelled();
  {
    std::string msg;
    int count = 0;
    Errc code = Errc::ok;
    for (const Error& e : errors)
      if (e.code != Errc::ok) msg += "\n  " + e.message, code = code == Errc::ok ? e.code : code, ++count;
    if (count == 1) return make_error(code, msg.substr(3));
    if (count > 1) return make_error(code, std::to_string(count) + " objects failed:" + msg);
  }
  stage_done("cubes", t);

  // 4. shared tiling and per-object parameters
  t = Clock::now();
  float min_scale = recipe.objects[0].render_scale;
  int slot = 1;
  for (size_t i = 0; i < n; ++i) {
    min_scale = std::min(min_scale, recipe.objects[i].render_scale);
    slot = std::max(slot, work[i].cubes.cube_size + 2 * kGutter);
  }
  const auto& dims = in.volume.grid.dims;
  std::array<uint32_t, 3> tdims{};
  for (size_t a = 0; a < 3; ++a) tdims[a] = uint32_t(std::ceil(double(dims[a]) / double(min_scale)));
  const uint64_t tiling_seed = derive_seed(recipe.settings.seed, 0x7111);
  const int colours = recipe.settings.colours;
  auto tiling = make_tiling(tdims, uint32_t(colours), tiling_seed);
  if (!tiling.ok()) return tiling.error();
  std::vector<uint8_t> tile_bytes(tiling->cells.begin(), tiling->cells.end());

  // Region values for the opacity ramps, gathered in one pass.
  std::vector<std::vector<float>> region_values(n);
  if (!in.object_of_voxel.empty())
    for (size_t v = 0; v < in.object_of_voxel.size(); ++v)
      if (const uint16_t o = in.object_of_voxel[v]) region_values[o - 1].push_back(in.volume.data[v]);
  std::vector<pack::ObjectParams> params(n);
  std::vector<float> otfn(256 * n);
  for (size_t i = 0; i < n; ++i) {
    const ObjectSpec& o = recipe.objects[i];
    pack::ObjectParams& p = params[i];
    std::memset(&p, 0, sizeof(p));
    p.label = uint32_t(i + 1);
    p.flags = (o.visible ? uint32_t(pack::kObjectVisible) : 0u) | uint32_t(pack::kObjectHasCubes) |
              (o.by_value_range ? uint32_t(pack::kObjectByValueRange) : 0u);
    std::snprintf(p.name, sizeof(p.name), "%s", o.name.c_str());
    float lo = 0, hi = 0;
    const auto tf = detail::opacity_ramp(o, region_values[i], in.vmin, in.vmax, lo, hi);
    std::copy(tf.begin(), tf.end(), otfn.begin() + ptrdiff_t(256 * i));
    p.value_min = lo, p.value_max = hi;
    p.render_scale = o.render_scale;
    p.ambient = o.ambient, p.diffuse = o.diffuse, p.opacity = o.opacity;
    for (int c = 0; c < 3; ++c) p.silhouette_rgb[c] = o.silhouette_rgb[size_t(c)];
    p.silhouette_strength = o.silhouette_strength;
    p.atlas_set = uint32_t(i);
    p.cube_size = uint32_t(work[i].cubes.cube_size);
    p.opacity_tf = uint32_t(i);
    p.texture_source = o.cubes_from_pack.empty() ? 0 : 1;
    p.input_hash = work[i].report.input_hash;
    work[i].report.region_voxels = int64_t(region_values[i].size());
  }
  stage_done("tiling", t);
  if (is_cancelled()) return cancelled();

  // 5. the pack
  t = Clock::now();
  const pack::Codec codec = recipe.settings.compression;
  PackWriter writer;
  const auto add = [&](uint32_t kind, const SectionShape& shape, std::span<const std::byte> bytes, pack::Codec c) {
    return writer.add(kind, 0, shape, bytes, c);
  };
  const std::array<float, 3> spacing = in.volume.grid.spacing;
  {
    const detail::EncodedVolume ev = detail::encode_volume(in.volume);
    SectionShape s;
    s.element_type = ev.element_type, s.rank = 3;
    for (size_t a = 0; a < 3; ++a) s.dims[a] = uint32_t(dims[a]), s.spacing[a] = spacing[a];
    s.value_range[0] = ev.min, s.value_range[1] = ev.max;
    report.volume_bytes = ev.bytes.size();
    // Uncompressed, so the runtime can upload it in place (SPEC.md SVOL).
    if (auto st = add(pack::kKindVolume, s, ev.bytes, pack::kCodecNone); !st.ok()) return st.error();
  }
  if (!in.object_of_voxel.empty()) {
    std::vector<int32_t> labels(in.object_of_voxel.begin(), in.object_of_voxel.end());
    auto vdb = encode_label_mask(dims, labels, spacing);
    if (!vdb.ok()) return vdb.error();
    SectionShape s;
    s.element_type = pack::kElemBytes, s.rank = 3;
    for (size_t a = 0; a < 3; ++a) s.dims[a] = uint32_t(dims[a]), s.spacing[a] = spacing[a];
    if (auto st = add(pack::kKindMask, s, *vdb, pack::kCodecNone); !st.ok()) return st.error();
    const auto t_field = Clock::now();
    if (auto st = detail::add_boundary_field(writer, dims, spacing, in.object_of_voxel, n, codec); !st.ok())
      return st.error();
    stage_done("outline", t_field);
  }
  {
    SectionShape s;
    s.element_type = pack::kElemU8, s.rank = 3;
    for (size_t a = 0; a < 3; ++a) s.dims[a] = tdims[a], s.spacing[a] = spacing[a] * min_scale;
    s.params[pack::kTilingColours] = uint32_t(colours);
    s.params[pack::kTilingSeed] = uint32_t(tiling_seed);
    if (auto st = add(pack::kKindTiling, s, std::as_bytes(std::span(tile_bytes)), codec); !st.ok()) return st.error();
  }
  {
    std::vector<const CubeBlock*> blocks;
    for (const ObjectWork& w : work) blocks.push_back(&w.cubes);
    const std::array<uint32_t, 3> adims = atlas_dims(int(n), slot, colours);
    auto atlas = assemble_atlas(blocks, slot, kGutter);
    if (!atlas.ok()) return atlas.error();
    SectionShape s;
    s.element_type = pack::kElemU8, s.channels = 4, s.rank = 3;
    for (size_t a = 0; a < 3; ++a) s.dims[a] = adims[a];
    s.params[pack::kAtlasSlotSize] = uint32_t(slot);
    s.params[pack::kAtlasSetCount] = uint32_t(n);
    s.params[pack::kAtlasColours] = uint32_t(colours);
    s.params[pack::kAtlasLayersPerSet] = pack::atlas_layers(uint32_t(colours));
    s.params[pack::kAtlasGutter] = uint32_t(kGutter);
    for (const ObjectWork& w : work) report.atlas_bytes += w.cubes.rgba.size();
    if (auto st = add(pack::kKindAtlas, s, std::as_bytes(std::span(*atlas)), codec); !st.ok()) return st.error();
  }
  {
    SectionShape s;
    s.element_type = pack::kElemStruct, s.rank = 1;
    s.dims[0] = uint32_t(n);
    if (auto st = add(pack::kKindObjects, s, std::as_bytes(std::span(params)), pack::kCodecNone); !st.ok()) return st.error();
  }
  {
    SectionShape s;
    s.element_type = pack::kElemF32, s.rank = 2;
    s.dims[0] = 256, s.dims[1] = uint32_t(n);
    s.value_range[0] = in.vmin, s.value_range[1] = in.vmax;
    if (auto st = add(pack::kKindOpacity, s, std::as_bytes(std::span(otfn)), codec); !st.ok()) return st.error();
  }
  report.full_texture_bytes = uint64_t(n) * uint64_t(in.volume.grid.voxel_count()) * 4;
  for (ObjectWork& w : work) report.objects.push_back(w.report);

  json meta;
  meta["tool"] = "limner-bake";
  meta["tool_version"] = LIMNER_VERSION_STRING;
  meta["format_version"] = std::to_string(pack::kVersionMajor) + "." + std::to_string(pack::kVersionMinor);
  {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    meta["created_utc"] = stamp;
  }
  meta["recipe_path"] = recipe.path;
  meta["recipe"] = json::parse(recipe.canonical_json);
  json inputs = json::array();
  for (const auto& [f, h] : in.file_hashes) {
    std::string role = "example";
    if (f == recipe.volume) role = "volume";
    else if (f == recipe.labels) role = "labels";
    else
      for (const ObjectSpec& o : recipe.objects) {
        if (f == o.sample.volume) role = "sample_volume";
        if (f == o.sample.labels) role = "sample_labels";
        if (f == o.cubes_from_pack) role = "cubes_from";
        if (o.example && f == o.example->mask) role = "example_mask";
      }
    inputs.push_back({{"role", role}, {"path", f}, {"xxh64", hex64(h)}});
  }
  meta["inputs"] = inputs;
  json grid;
  grid["dims"] = dims;
  grid["spacing"] = spacing;
  grid["affine"] = in.volume.grid.affine;
  grid["stored_type"] = voxel_type_name(in.volume.stored_type);
  meta["volume"] = grid;
  meta["tiling"] = {{"dims", tdims}, {"colours", colours}, {"seed", tiling_seed}, {"cell_voxels", min_scale}};
  json objs = json::array();
  for (size_t i = 0; i < n; ++i) {
    const ObjectSpec& o = recipe.objects[i];
    const ObjectReport& r = work[i].report;
    json j = {{"name", o.name},
              {"label", r.label},
              {"source_labels", o.labels},
              {"input_hash", hex64(r.input_hash)},
              {"source", r.source},
              {"reused", r.source == "reused"},
              {"atlas_set", i},
              {"cube_size", work[i].cubes.cube_size},
              {"region_voxels", r.region_voxels},
              {"seconds", r.seconds},
              {"seconds_by_step", {{"example", r.example_seconds}, {"select", r.select_seconds},
                                   {"transfer", r.transfer_seconds}, {"cubes", r.cubes_seconds}}}};
    if (r.source == "baked") {
      j["sample"] = {{"volume", work[i].sample_volume},
                     {"box", {r.sample.origin[0], r.sample.origin[1], r.sample.origin[2], r.sample.size[0],
                              r.sample.size[1], r.sample.size[2]}}};
      j["colour_transfer_clusters"] = work[i].transfer_clusters;
    }
    if (!o.cubes_from_pack.empty()) j["cubes_from"] = o.cubes_from_pack + "#" + o.cubes_from_name;
    objs.push_back(j);
  }
  meta["objects"] = objs;
  json timings = json::object();
  for (const auto& [name, s] : report.stage_seconds) timings[name] = s;
  meta["timings_s"] = timings;
  if (auto st = writer.add_json(pack::kKindMeta, 0, meta.dump(2), codec); !st.ok()) return st.error();
  if (is_cancelled()) return cancelled();
  if (auto st = writer.write_file(options.out); !st.ok()) return st.error();
  report.pack_bytes = uint64_t(fs::file_size(options.out, ec));
  stage_done("write", t);
  report.stage_seconds.emplace_back("total", seconds_since(t_all));
  return report;
}

}  // namespace limner
