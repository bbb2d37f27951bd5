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

namespace limner {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Error cancelled() { return make_error(Errc::cancelled, "bake interrupted; no pack was written"); }

// Everything loaded once and shared read-only by the object tasks.
struct Inputs {
  Volume volume;
  LabelVolume labels;                       // empty labels = unsegmented
  std::vector<uint16_t> object_of_voxel;    // 0 = background, i + 1 = object i (segmented)
  std::map<std::string, uint64_t> file_hashes;
  std::map<std::string, Volume> other_volumes;        // sample volumes other than the recipe's
  std::map<std::string, LabelVolume> other_labels;
  float vmin = 0, vmax = 0;
};

struct ObjectWork {
  ObjectReport report;
  pack::ObjectParams params{};
  detail::CubeBlock cubes;
  int transfer_clusters = 0;  // example clusters (0 = no colour transfer)
  std::string sample_volume;
  std::array<float, 256> opacity{};
};

std::string object_tag(const Recipe& r, size_t i) {
  return "objects[" + std::to_string(i) + "] (" + r.objects[i].name + ")";
}

std::string box_string(const Box& b) {
  return std::to_string(b.size[0]) + "x" + std::to_string(b.size[1]) + "x" + std::to_string(b.size[2]) + " at (" +
         std::to_string(b.origin[0]) + "," + std::to_string(b.origin[1]) + "," + std::to_string(b.origin[2]) + ")";
}

void minmax(const Volume& v, float& lo, float& hi) {
  lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float x : v.data) lo = std::min(lo, x), hi = std::max(hi, x);
  if (v.data.empty()) lo = hi = 0;
}

// --- stage 1: inputs ---
Status load_inputs(const Recipe& recipe, Inputs& in) {
  std::vector<std::string> problems;
  auto vol = read_volume(recipe.volume);
  if (!vol.ok()) return vol.error();
  in.volume = std::move(*vol);
  if (in.volume.channels != 1)
    return make_error(Errc::bad_input, "volume: " + recipe.volume + " has " + std::to_string(in.volume.channels) +
                                           " channels; the pack stores a scalar volume");
  minmax(in.volume, in.vmin, in.vmax);
  if (!recipe.labels.empty()) {
    auto lab = read_labels(recipe.labels);
    if (!lab.ok()) return lab.error();
    in.labels = std::move(*lab);
    if (auto s = check_same_grid(in.volume.grid, recipe.volume, in.labels.grid, recipe.labels); !s.ok()) return s;
    // Source label -> object; every label of the recipe must occur.
    std::map<int32_t, uint16_t> object_of_label;
    for (size_t i = 0; i < recipe.objects.size(); ++i)
      for (int32_t l : recipe.objects[i].labels) object_of_label[l] = uint16_t(i + 1);
    int32_t max_label = 0;
    for (int32_t l : in.labels.labels) max_label = std::max(max_label, l);
    std::vector<uint16_t> lut(size_t(max_label) + 1, 0);
    for (auto [l, o] : object_of_label)
      if (l <= max_label) lut[size_t(l)] = o;
    std::vector<uint8_t> seen(size_t(max_label) + 1, 0);
    in.object_of_voxel.resize(in.labels.labels.size());
    for (size_t v = 0; v < in.labels.labels.size(); ++v) {
      const int32_t l = in.labels.labels[v];
      if (l > 0) {
        seen[size_t(l)] = 1;
        in.object_of_voxel[v] = lut[size_t(l)];
      } else {
        in.object_of_voxel[v] = 0;
      }
    }
    for (size_t i = 0; i < recipe.objects.size(); ++i)
      for (int32_t l : recipe.objects[i].labels)
        if (l > max_label || !seen[size_t(l)])
          problems.push_back(object_tag(recipe, i) + ": label " + std::to_string(l) + " is absent from " + recipe.labels);
  }
  for (const ObjectSpec& o : recipe.objects) {
    if (!o.sample.volume.empty() && !in.other_volumes.count(o.sample.volume)) {
      auto v = read_volume(o.sample.volume);
      if (!v.ok()) return v.error();
      in.other_volumes.emplace(o.sample.volume, std::move(*v));
    }
    if (!o.sample.labels.empty() && !in.other_labels.count(o.sample.labels)) {
      auto l = read_labels(o.sample.labels);
      if (!l.ok()) return l.error();
      if (auto s = check_same_grid(in.other_volumes.at(o.sample.volume).grid, o.sample.volume, l->grid, o.sample.labels);
          !s.ok())
        return s;
      in.other_labels.emplace(o.sample.labels, std::move(*l));
    }
  }
  if (!problems.empty()) {
    std::string msg = std::to_string(problems.size()) + " problem(s):";
    for (const auto& p : problems) msg += "\n  " + p;
    return make_error(Errc::bad_input, msg);
  }
  return {};
}

Status hash_inputs(const Recipe& recipe, Inputs& in) {
  std::set<std::string> files{recipe.volume};
  if (!recipe.labels.empty()) files.insert(recipe.labels);
  for (const ObjectSpec& o : recipe.objects) {
    for (const std::string* f : {&o.sample.volume, &o.sample.labels, &o.cubes_from_pack})
      if (!f->empty()) files.insert(*f);
    if (o.example) {
      files.insert(o.example->image);
      if (!o.example->mask.empty()) files.insert(o.example->mask);
    }
  }
  for (const std::string& f : files) {
    auto h = hash_file(f);
    if (!h.ok()) return h.error();
    in.file_hashes[f] = *h;
  }
  return {};
}

// Hash of what determines an object's cubes: its input files, cube settings, shared settings.
uint64_t object_input_hash(const Recipe& recipe, const ObjectSpec& o, const Inputs& in) {
  json key;
  key["object"] = json::parse(o.cube_settings_json);
  key["settings"] = json::parse(recipe.settings_json);
  key["name"] = o.name;  // the per-object seed derives from the name
  auto h = [&](const std::string& f) { return f.empty() ? std::string() : detail::hex64(in.file_hashes.at(f)); };
  if (!o.cubes_from_pack.empty()) {
    key["cubes_from"] = h(o.cubes_from_pack);
  } else {
    key["volume"] = h(o.sample.volume.empty() ? recipe.volume : o.sample.volume);
    key["labels"] = h(o.sample.labels.empty() ? (o.sample.volume.empty() ? recipe.labels : "") : o.sample.labels);
    if (o.example) key["example"] = h(o.example->image) + h(o.example->mask);
  }
  const std::string s = key.dump();
  return xxhash64(s.data(), s.size(), 0x4C494D4E);
}

// --- stage 2: per object ---
// The region the sample is searched in, on the sample volume's grid.
std::vector<uint8_t> sample_region(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv) {
  const ObjectSpec& o = recipe.objects[index];
  std::vector<uint8_t> region(sv.data.size(), 0);
  const bool own_volume = o.sample.volume.empty();
  const LabelVolume* labels = !o.sample.labels.empty() ? &in.other_labels.at(o.sample.labels)
                              : own_volume && !recipe.labels.empty() ? &in.labels
                                                                     : nullptr;
  if (o.sample.kind == SampleSpec::Kind::label) {
    for (size_t v = 0; v < region.size(); ++v) region[v] = labels && labels->labels[v] == o.sample.label;
  } else if (o.by_value_range) {
    for (size_t v = 0; v < region.size(); ++v) region[v] = sv.data[v] >= o.value_lo && sv.data[v] <= o.value_hi;
  } else if (own_volume && labels) {
    for (size_t v = 0; v < region.size(); ++v) region[v] = in.object_of_voxel[v] == index + 1;
  } else if (labels) {
    const std::set<int32_t> mine(o.labels.begin(), o.labels.end());
    for (size_t v = 0; v < region.size(); ++v) region[v] = mine.count(labels->labels[v]) != 0;
  } else {
    std::fill(region.begin(), region.end(), uint8_t(1));  // another volume without labels: all of it
  }
  return region;
}

Result<Image> load_example_full(const ExampleSpec& e);

// Box-filters an image (and its mask, by majority) by an integer factor so it has at most
// `max_pixels` pixels: colour statistics stay, the cluster fit gets faster.
Image shrink(Image img, int max_pixels) {
  const int64_t px = int64_t(img.width) * img.height;
  const int f = int(std::ceil(std::sqrt(double(px) / double(max_pixels))));
  if (f <= 1) return img;
  Image s;
  s.width = img.width / f, s.height = img.height / f;
  s.rgb.assign(size_t(s.width) * size_t(s.height) * 3, 0.f);
  if (!img.mask.empty()) s.mask.assign(size_t(s.width) * size_t(s.height), 0);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      float acc[3] = {0, 0, 0};
      int inside = 0;
      for (int dy = 0; dy < f; ++dy)
        for (int dx = 0; dx < f; ++dx) {
          const size_t i = size_t(y * f + dy) * size_t(img.width) + size_t(x * f + dx);
          for (int c = 0; c < 3; ++c) acc[c] += img.rgb[3 * i + size_t(c)];
          if (!img.mask.empty()) inside += img.mask[i] != 0;
        }
      const size_t o = size_t(y) * size_t(s.width) + size_t(x);
      for (int c = 0; c < 3; ++c) s.rgb[3 * o + size_t(c)] = acc[c] / float(f * f);
      if (!img.mask.empty()) s.mask[o] = uint8_t(2 * inside > f * f);
    }
  return s;
}

Result<Image> load_example(const ExampleSpec& e, int max_pixels) {
  auto loaded = load_example_full(e);
  if (!loaded.ok()) return loaded;
  return shrink(std::move(*loaded), max_pixels);
}

Result<Image> load_example_full(const ExampleSpec& e) {
  auto img = read_image(e.image);
  if (!img.ok()) return img.error();
  if (e.crop) {
    const auto [x, y, w, h] = *e.crop;
    if (int64_t(x) + w > img->width || int64_t(y) + h > img->height)
      return make_error(Errc::bad_input, e.image + ": crop [" + std::to_string(x) + "," + std::to_string(y) + "," +
                                             std::to_string(w) + "," + std::to_string(h) + "] exceeds the image (" +
                                             std::to_string(img->width) + "x" + std::to_string(img->height) + ")");
    Image c;
    c.width = w, c.height = h;
    c.rgb.resize(size_t(w) * size_t(h) * 3);
    for (int r = 0; r < h; ++r)
      std::copy_n(img->rgb.begin() + (ptrdiff_t(y + r) * img->width + x) * 3, size_t(w) * 3, c.rgb.begin() + ptrdiff_t(r) * w * 3);
    return c;
  }
  if (!e.mask.empty()) {
    auto m = read_mask_image(e.mask, img->width, img->height);
    if (!m.ok()) return m.error();
    img->mask = std::move(*m);
  }
  return img;
}

// Default opacity ramp: a smooth step from the region's 2nd to its 30th percentile (label objects)
// or a smooth band over [lo, hi] (value-range objects), times the object's opacity, over 256
// entries spanning the pack volume's value range.
std::array<float, 256> opacity_ramp(const ObjectSpec& o, std::span<const float> region_values, float vmin, float vmax,
                                    float& p_lo, float& p_hi) {
  std::array<float, 256> tf{};
  const float span = vmax > vmin ? vmax - vmin : 1.0f;
  auto smooth = [](float a, float b, float x) {
    const float t = std::clamp((x - a) / std::max(b - a, 1e-6f), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
  };
  if (o.by_value_range) {
    p_lo = o.value_lo, p_hi = o.value_hi;
    const float w = 0.1f * (o.value_hi - o.value_lo);
    for (int i = 0; i < 256; ++i) {
      const float v = vmin + span * float(i) / 255.0f;
      tf[size_t(i)] = o.opacity * smooth(o.value_lo - w, o.value_lo + w, v) * (1 - smooth(o.value_hi - w, o.value_hi + w, v));
    }
    return tf;
  }
  std::vector<int64_t> hist(256, 0);
  for (float v : region_values) hist[size_t(std::clamp(int((v - vmin) / span * 255.0f + 0.5f), 0, 255))]++;
  auto percentile = [&](double q) {
    const double want = q * double(region_values.size());
    double acc = 0;
    for (int i = 0; i < 256; ++i)
      if ((acc += double(hist[size_t(i)])) >= want) return vmin + span * float(i) / 255.0f;
    return vmax;
  };
  p_lo = percentile(0.02), p_hi = percentile(0.98);
  const float a = p_lo, b = std::max(percentile(0.30), p_lo + span / 255.0f);
  for (int i = 0; i < 256; ++i) tf[size_t(i)] = o.opacity * smooth(a, b, vmin + span * float(i) / 255.0f);
  return tf;
}

Status bake_object(const Recipe& recipe, size_t index, const Inputs& in, ObjectWork& w) {
  const ObjectSpec& o = recipe.objects[index];
  const std::string tag = object_tag(recipe, index);
  const Volume& sv = o.sample.volume.empty() ? in.volume : in.other_volumes.at(o.sample.volume);
  float slo = in.vmin, shi = in.vmax;
  if (!o.sample.volume.empty()) minmax(sv, slo, shi);

  auto t = Clock::now();
  std::optional<Image> example;
  if (o.example) {
    auto img = load_example(*o.example, recipe.settings.example_pixels);
    if (!img.ok()) return make_error(img.error().code, tag + ".example: " + img.error().message);
    example = std::move(*img);
  }
  w.report.example_seconds = seconds_since(t);
  t = Clock::now();

  const int64_t C = o.cube_size;
  Box box;
  if (o.sample.kind == SampleSpec::Kind::box) {
    box = o.sample.box;
    for (size_t a = 0; a < 3; ++a)
      if (box.origin[a] + box.size[a] > sv.grid.dims[a])
        return make_error(Errc::bad_input, tag + ".sample.box: " + box_string(box) + " exceeds the volume");
    for (size_t a = 0; a < 3; ++a)
      if (box.size[a] < 2 * C)
        return make_error(Errc::bad_input, tag + ".sample.box: " + box_string(box) + " is smaller than two cubes (" +
                                               std::to_string(2 * C) + " voxels) on an axis");
  } else {
    const std::vector<uint8_t> region = sample_region(recipe, index, in, sv);
    const MaskView mask{sv.grid.dims, region};
    const auto candidates = near_largest_boxes(mask, {2 * C, 2 * C, 2 * C}, 0.9, 32);
    if (candidates.empty()) {
      const Box any = largest_box(mask);
      return make_error(Errc::bad_input,
                        tag + ": region too small for cube_size " + std::to_string(C) + ": the largest box inside it is " +
                            (any.voxel_count() ? box_string(any) : std::string("empty")) + ", a sample needs " +
                            std::to_string(2 * C) + " voxels (two cubes) on every axis; lower cube_size or give a sample");
    }
    TextureStats target;
    if (example) target = stats_of_image(*example);
    box = candidates[pick_box_by_stats(sv, candidates, slo, shi, example ? &target : nullptr)];
  }
  w.report.sample = box;
  w.report.select_seconds = seconds_since(t);
  t = Clock::now();
  w.sample_volume = o.sample.volume.empty() ? recipe.volume : o.sample.volume;

  Volume sample = crop(sv, box);
  if (example) {
    TransferOptions to;
    to.threshold = recipe.settings.threshold;
    to.max_clusters = recipe.settings.max_clusters;
    TransferReport tr;
    auto rgb = transfer_colors(sample, {}, *example, to, &tr);
    if (!rgb.ok()) return make_error(rgb.error().code, tag + ": colour transfer: " + rgb.error().message);
    w.transfer_clusters = int(tr.example.clusters.size());
    sample = std::move(*rgb);
  }
  w.report.transfer_seconds = seconds_since(t);
  t = Clock::now();
  CubeSynthesisOptions co;
  co.cube_size = int(C);
  co.seed = derive_seed(recipe.settings.seed, xxhash64(o.name.data(), o.name.size()));
  auto mode = parse_edge_mode(recipe.settings.edges);
  if (!mode.ok()) return mode.error();
  co.edges = *mode;
  auto set = synthesize_cubes(sample, co);
  if (!set.ok()) return make_error(set.error().code, tag + ": cube synthesis: " + set.error().message);
  if (set->channels == 1) set->value_min = slo, set->value_max = shi;  // keep greys comparable between objects
  auto block = detail::cube_block_from_set(*set);
  if (!block.ok()) return make_error(block.error().code, tag + ": " + block.error().message);
  w.cubes = std::move(*block);
  w.report.cubes_seconds = seconds_since(t);
  w.report.source = "baked";
  return {};
}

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
  if (auto s = load_inputs(recipe, in); !s.ok()) return s.error();
  if (auto s = hash_inputs(recipe, in); !s.ok()) return s.error();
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
    w.report.input_hash = object_input_hash(recipe, o, in);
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
      w.cubes = src->second.cubes;
      w.report.source = "cubes_from";
      continue;
    }
    auto old = previous.find(o.name);
    if (old != previous.end() && (old->second.params.flags & pack::kObjectHasCubes) &&
        old->second.params.input_hash == w.report.input_hash && old->second.cubes.colours == 2) {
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
        if (auto s = bake_object(recipe, i, in, work[i]); !s.ok()) errors[i] = s.error();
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
    slot = std::max(slot, work[i].cubes.cube_size);
  }
  const auto& dims = in.volume.grid.dims;
  std::array<uint32_t, 3> tdims{};
  for (size_t a = 0; a < 3; ++a) tdims[a] = uint32_t(std::ceil(double(dims[a]) / double(min_scale)));
  const uint64_t tiling_seed = derive_seed(recipe.settings.seed, 0x7111);
  auto tiling = make_tiling(tdims, 2, tiling_seed);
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
    const auto tf = opacity_ramp(o, region_values[i], in.vmin, in.vmax, lo, hi);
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
  }
  {
    SectionShape s;
    s.element_type = pack::kElemU8, s.rank = 3;
    for (size_t a = 0; a < 3; ++a) s.dims[a] = tdims[a], s.spacing[a] = spacing[a] * min_scale;
    s.params[pack::kTilingColours] = 2;
    s.params[pack::kTilingSeed] = uint32_t(tiling_seed);
    if (auto st = add(pack::kKindTiling, s, std::as_bytes(std::span(tile_bytes)), codec); !st.ok()) return st.error();
  }
  {
    std::vector<const detail::CubeBlock*> blocks;
    for (const ObjectWork& w : work) blocks.push_back(&w.cubes);
    std::array<uint32_t, 3> adims{};
    const std::vector<uint8_t> atlas = detail::assemble_atlas(blocks, slot, 2, adims);
    SectionShape s;
    s.element_type = pack::kElemU8, s.channels = 4, s.rank = 3;
    for (size_t a = 0; a < 3; ++a) s.dims[a] = adims[a];
    s.params[pack::kAtlasSlotSize] = uint32_t(slot);
    s.params[pack::kAtlasSetCount] = uint32_t(n);
    s.params[pack::kAtlasColours] = 2;
    s.params[pack::kAtlasLayersPerSet] = pack::atlas_layers(2);
    for (const ObjectWork& w : work) report.atlas_bytes += w.cubes.rgba.size();
    if (auto st = add(pack::kKindAtlas, s, std::as_bytes(std::span(atlas)), codec); !st.ok()) return st.error();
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
    inputs.push_back({{"role", role}, {"path", f}, {"xxh64", detail::hex64(h)}});
  }
  meta["inputs"] = inputs;
  json grid;
  grid["dims"] = dims;
  grid["spacing"] = spacing;
  grid["affine"] = in.volume.grid.affine;
  grid["stored_type"] = voxel_type_name(in.volume.stored_type);
  meta["volume"] = grid;
  meta["tiling"] = {{"dims", tdims}, {"colours", 2}, {"seed", tiling_seed}, {"cell_voxels", min_scale}};
  json objs = json::array();
  for (size_t i = 0; i < n; ++i) {
    const ObjectSpec& o = recipe.objects[i];
    const ObjectReport& r = work[i].report;
    json j = {{"name", o.name},
              {"label", r.label},
              {"source_labels", o.labels},
              {"input_hash", detail::hex64(r.input_hash)},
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
