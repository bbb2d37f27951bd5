// The bake as its stages: load and check the inputs, plan which objects to bake or reuse, colour
// transfer + cube synthesis per object (objects in parallel), the shared tiling and the object
// table, then the pack (PackAssembler), written atomically.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>

#include "limner/pack.h"
#include "limner/pipeline.h"
#include "limner/progress.h"
#include "pack_assembler.h"
#include "pipeline_internal.h"
#include "small_helpers.h"

namespace limner {
namespace {

namespace fs = std::filesystem;
using detail::Inputs;
using detail::object_tag;
using detail::ObjectWork;
using detail::PackedObject;

Error cancelled() { return make_error(Errc::cancelled, "bake interrupted; no pack was written"); }

// Stage timings: into the report and, unless quiet, one line each on stderr.
struct StageClock {
  BakeReport& report;
  bool quiet;
  void done(const char* name, SteadyClock::time_point t) const {
    const double s = seconds_since(t);
    report.stage_seconds.emplace_back(name, s);
    print(name, s);
  }
  void print(const char* name, double s) const {
    if (!quiet) std::fprintf(stderr, "bake: %-8s %7.2f s\n", name, s);
  }
};

// The cube set an object takes from another pack (cubes_from), with the message for each refusal.
Result<CubeBlock> cubes_from(const Recipe& recipe, size_t i,
                             std::map<std::string, std::map<std::string, PackedObject>>& packs) {
  const ObjectSpec& o = recipe.objects[i];
  auto it = packs.find(o.cubes_from_pack);
  if (it == packs.end()) {
    auto tp = detail::read_packed_objects(o.cubes_from_pack);
    if (!tp.ok()) return make_error(tp.error().code, object_tag(recipe, i) + ".cubes_from: " + tp.error().message);
    it = packs.emplace(o.cubes_from_pack, std::move(*tp)).first;
  }
  auto src = it->second.find(o.cubes_from_name);
  if (src == it->second.end() || !(src->second.params.flags & pack::kObjectHasCubes)) {
    std::string names;
    for (const auto& [name, po] : it->second)
      if (po.params.flags & pack::kObjectHasCubes) names += (names.empty() ? "" : ", ") + name;
    return make_error(Errc::not_found, object_tag(recipe, i) + ".cubes_from: " + o.cubes_from_pack +
                                           " has no object \"" + o.cubes_from_name + "\" with cubes (it has: " + names +
                                           ")");
  }
  if (src->second.cubes.colours != recipe.settings.colours)
    return make_error(Errc::bad_input, object_tag(recipe, i) + ".cubes_from: \"" + o.cubes_from_name + "\" has " +
                                           std::to_string(src->second.cubes.colours) +
                                           " colours per axis; this pack's " + "tiling (settings.colours) has " +
                                           std::to_string(recipe.settings.colours));
  return src->second.cubes;
}

// Stage 2: each object's cubes from another pack (cubes_from), from the previous pack when its
// inputs are unchanged (reused), or marked to be baked. Returns which objects need baking.
Result<std::vector<bool>> plan_objects(const Recipe& recipe, const BakeOptions& options, bool out_exists,
                                       const Inputs& in, std::vector<ObjectWork>& work) {
  const size_t n = recipe.objects.size();
  std::map<std::string, PackedObject> previous;
  const std::string reuse_path = !options.reuse.empty() ? options.reuse : out_exists ? options.out : "";
  if (!reuse_path.empty()) {
    auto prev = detail::read_packed_objects(reuse_path);
    if (prev.ok())
      previous = std::move(*prev);
    else if (!options.reuse.empty())
      return make_error(prev.error().code, "--reuse: " + prev.error().message);
    else if (!options.quiet)
      std::fprintf(stderr, "bake: not reusing %s: %s\n", reuse_path.c_str(), prev.error().message.c_str());
  }
  std::map<std::string, std::map<std::string, PackedObject>> texture_packs;
  std::vector<bool> needs_bake(n, false);
  for (size_t i = 0; i < n; ++i) {
    const ObjectSpec& o = recipe.objects[i];
    ObjectWork& w = work[i];
    w.report.name = o.name;
    w.report.label = uint32_t(i + 1);
    w.report.input_hash = detail::object_input_hash(recipe, o, in);
    if (!o.cubes_from_pack.empty()) {
      auto cubes = cubes_from(recipe, i, texture_packs);
      if (!cubes.ok()) return cubes.error();
      w.cubes = std::move(*cubes);
      w.report.source = "cubes_from";
      continue;
    }
    auto old = previous.find(o.name);
    if (old != previous.end() && (old->second.params.flags & pack::kObjectHasCubes) &&
        old->second.params.input_hash == w.report.input_hash && old->second.cubes.colours == recipe.settings.colours) {
      w.cubes = old->second.cubes;
      // A reused solid keeps the solids' default scale (a recipe's own render_scale overrides it).
      // META says where the cubes came from; a pack without that says it by its render scale.
      const float solid_scale = detail::solid_render_scale(int(old->second.params.cube_size));
      const std::string& from = old->second.texture_source;
      w.report.texture_source = from;
      if (from == "example" || from == "guided" || (from.empty() && old->second.params.render_scale == solid_scale))
        w.default_render_scale = solid_scale;
      w.report.source = "reused";
      continue;
    }
    needs_bake[i] = true;
  }
  return needs_bake;
}

// The objects to bake, each example's first object first: the first of each prepares what the
// others share (detail::SharedExample), and objects of different examples prepare side by side
// rather than wait for one another. Each object's result does not depend on the order.
std::vector<size_t> bake_order(const Recipe& recipe, const std::vector<bool>& needs_bake) {
  std::map<std::string, size_t> seen;           // objects so far per example
  std::vector<std::pair<size_t, size_t>> rank;  // (place within its example, object)
  for (size_t i = 0; i < recipe.objects.size(); ++i)
    if (needs_bake[i]) {
      const auto& e = recipe.objects[i].example;
      rank.emplace_back(e ? seen[detail::example_key(*e)]++ : 0, i);
    }
  std::stable_sort(rank.begin(), rank.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<size_t> order;
  for (const auto& r : rank) order.push_back(r.second);
  return order;
}

// Stage 3: sample, colour transfer and cubes of every object to bake, objects in parallel.
Status bake_objects(const Recipe& recipe, const BakeOptions& options, const Inputs& in,
                    const std::vector<bool>& needs_bake, std::vector<ObjectWork>& work) {
  auto is_cancelled = [&] { return options.cancel && options.cancel->load(); };
  const size_t n = work.size();
  std::vector<Error> errors(n);
  int64_t to_bake = 0;
  for (bool b : needs_bake) to_bake += b;
  {
    Progress bar("cubes", to_bake, options.progress && !options.quiet && isatty(2) != 0);
    const std::vector<size_t> order = bake_order(recipe, needs_bake);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(
          size_t(0), order.size(),
          [&](size_t k) {
            const size_t i = order[k];
            if (is_cancelled()) {
              errors[i] = cancelled();
              return;
            }
            const auto t = SteadyClock::now();
            if (auto s = detail::bake_object(recipe, i, in, work[i]); !s.ok()) errors[i] = s.error();
            work[i].report.seconds = seconds_since(t);
            bar.advance(1);
          },
          tbb::simple_partitioner());
    });
  }
  if (is_cancelled()) return cancelled();
  // Every failed object is named, not only the first.
  std::string msg;
  int count = 0;
  Errc code = Errc::ok;
  for (const Error& e : errors)
    if (e.code != Errc::ok) msg += "\n  " + e.message, code = code == Errc::ok ? e.code : code, ++count;
  if (count == 1) return make_error(code, msg.substr(3));
  if (count > 1) return make_error(code, std::to_string(count) + " objects failed:" + msg);
  return {};
}

}  // namespace

Result<uint64_t> hash_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return make_error(Errc::io_error, path + ": cannot read");
  const std::streamoff size = f.tellg();
  if (size < 0) return make_error(Errc::io_error, path + ": cannot read its size");
  std::vector<char> bytes(static_cast<size_t>(size));
  f.seekg(0);
  if (!f.read(bytes.data(), size)) return make_error(Errc::io_error, path + ": read error");
  return xxhash64(bytes.data(), bytes.size());
}

Result<BakeReport> bake(const Recipe& recipe, const BakeOptions& options) {
  BakeReport report;
  const auto t_all = SteadyClock::now();
  auto is_cancelled = [&] { return options.cancel && options.cancel->load(); };
  const StageClock clock{report, options.quiet};
  if (options.out.empty()) return make_error(Errc::invalid_argument, "bake: no output path");
  std::error_code ec;
  const bool out_exists = fs::exists(options.out, ec);
  if (out_exists && !options.force)
    return make_error(Errc::invalid_argument, options.out + ": exists; pass --force to overwrite it");
  if (recipe.objects.empty()) return make_error(Errc::bad_input, "recipe has no objects");

  auto t = SteadyClock::now();
  Inputs in;
  // The input files' hashes read the files again: beside the load, which inflates on one core.
  auto hashing = std::async(std::launch::async, [&] { return detail::hash_inputs(recipe); });
  const Status loaded = detail::load_inputs(recipe, in, options.max_dim);
  auto hashes = hashing.get();
  if (!loaded.ok()) return loaded.error();
  if (!hashes.ok()) return hashes.error();
  in.file_hashes = std::move(*hashes);
  report.dims = in.volume.grid.dims;
  report.level = in.level;
  clock.done("load", t);
  if (is_cancelled()) return cancelled();

  t = SteadyClock::now();
  std::vector<ObjectWork> work(recipe.objects.size());
  auto needs_bake = plan_objects(recipe, options, out_exists, in, work);
  if (!needs_bake.ok()) return needs_bake.error();
  clock.done("reuse", t);

  t = SteadyClock::now();
  if (auto s = bake_objects(recipe, options, in, *needs_bake, work); !s.ok()) return s.error();
  clock.done("cubes", t);

  t = SteadyClock::now();
  auto tiling = detail::make_shared_tiling(recipe, in, work);
  if (!tiling.ok()) return tiling.error();
  const detail::ObjectTables tables = detail::make_object_tables(recipe, in, work);
  clock.done("tiling", t);
  if (is_cancelled()) return cancelled();

  t = SteadyClock::now();
  const std::string previous = !options.reuse.empty() ? options.reuse : out_exists ? options.out : "";
  auto views = detail::carry_views(recipe, previous);
  if (!views.ok()) return views.error();
  for (const std::string& w : views->warnings) {
    if (!options.quiet) std::fprintf(stderr, "bake: warning: %s\n", w.c_str());
    report.warnings.push_back(w);
  }
  // The sections need the scan (once), the objects per voxel and the grids: what served the
  // object tasks (the labels as read, other sample volumes, their feature cells) goes first.
  std::vector<int32_t>().swap(in.labels.labels);
  in.other_volumes.clear();
  in.other_labels.clear();
  in.sample_cells.clear();
  in.region_buffers->free.clear();
  in.shared_examples.clear();  // reused objects never let go of their share
  // The sub-stages' lines wait for the bar's to end.
  std::vector<std::pair<const char*, double>> sub_stages;
  {
    Progress bar("write", detail::PackAssembler::progress_units(),
                 options.progress && !options.quiet && isatty(2) != 0);
    detail::PackAssembler pack(
        {recipe, in, work, *tiling, tables, *views, &in.volume.data}, report,
        [&](const char* name, SteadyClock::time_point start) {
          sub_stages.emplace_back(name, seconds_since(start));
          report.stage_seconds.push_back(sub_stages.back());
        },
        &bar);
    if (auto s = pack.add_sections(); !s.ok()) return s.error();
    report.full_texture_bytes = uint64_t(work.size()) * uint64_t(in.volume.grid.voxel_count()) * 4;
    for (const ObjectWork& w : work) report.objects.push_back(w.report);
    if (auto s = pack.add_meta(); !s.ok()) return s.error();
    if (is_cancelled()) return cancelled();
    if (auto s = pack.write(options.out); !s.ok()) return s.error();
  }
  for (const auto& [name, s] : sub_stages) clock.print(name, s);
  report.pack_bytes = uint64_t(fs::file_size(options.out, ec));
  clock.done("write", t);
  report.stage_seconds.emplace_back("total", seconds_since(t_all));
  return report;
}

}  // namespace limner
