// Stages of the bake before the pack is assembled: inputs, hashes, and one object's sample,
// colour transfer and cubes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "limner/color_transfer.h"
#include "limner/cubes.h"
#include "limner/pack.h"
#include "limner/pipeline.h"
#include "limner/tiling.h"
#include "pipeline_internal.h"
#include "small_helpers.h"

namespace limner::detail {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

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
const Volume& sample_volume_of(const Recipe& recipe, size_t index, const Inputs& in) {
  const ObjectSpec& o = recipe.objects[index];
  return o.sample.volume.empty() ? in.volume : in.other_volumes.at(o.sample.volume);
}

// The labels on the sample volume's grid: the sample's own, or the recipe's for the pack volume.
const LabelVolume* sample_labels(const Recipe& recipe, size_t index, const Inputs& in) {
  const ObjectSpec& o = recipe.objects[index];
  if (!o.sample.labels.empty()) return &in.other_labels.at(o.sample.labels);
  return o.sample.volume.empty() && !recipe.labels.empty() ? &in.labels : nullptr;
}

// What the sample of object `index` needs of its volume: a given box inside it, and every side
// at least two cubes (the only refusal left for `auto`).
// An object's recipe box on the voxels it samples: a box on the recipe's own scan is given in the
// scan's voxels, so a smaller level (--max-dim) divides it by the level's factors.
Box sample_box(const ObjectSpec& o, const Inputs& in) {
  Box b = o.sample.box;
  if (!o.sample.volume.empty()) return b;
  for (size_t a = 0; a < 3; ++a) {
    const int64_t end = (b.origin[a] + b.size[a] + in.level[a] - 1) / in.level[a];
    b.origin[a] /= in.level[a];
    b.size[a] = end - b.origin[a];
  }
  return b;
}

Status check_sample(const Recipe& recipe, size_t index, const Inputs& in) {
  const ObjectSpec& o = recipe.objects[index];
  if (!o.cubes_from_pack.empty()) return {};
  // A solid from the example needs no box of the scan; "auto" then takes the solid.
  const bool may_use_solid =
      o.example && (o.sample.source == SampleSpec::Source::example || o.sample.source == SampleSpec::Source::automatic);
  const Volume& sv = sample_volume_of(recipe, index, in);
  const std::string file = fs::path(o.sample.volume.empty() ? recipe.volume : o.sample.volume).filename().string();
  const auto& d = sv.grid.dims;
  const std::string dims = std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
  const int64_t C = o.cube_size;
  const std::string tag = object_tag(recipe, index);
  if (o.sample.kind == SampleSpec::Kind::label) {
    const LabelVolume* labels = sample_labels(recipe, index, in);
    if (!labels)
      return make_error(Errc::bad_input,
                        tag + ".sample.label: " + file + " has no labels here; give \"labels\" beside \"volume\"");
    if (std::find(labels->labels.begin(), labels->labels.end(), o.sample.label) == labels->labels.end())
      return make_error(Errc::bad_input,
                        tag + ".sample.label: label " + std::to_string(o.sample.label) + " is absent from " +
                            fs::path(o.sample.labels.empty() ? recipe.labels : o.sample.labels).filename().string());
  }
  if (o.sample.kind == SampleSpec::Kind::box) {
    const Box b = sample_box(o, in);
    for (size_t a = 0; a < 3; ++a)
      if (b.origin[a] + b.size[a] > d[a])
        return make_error(Errc::bad_input, tag + ".sample.box: " + box_string(b) + " exceeds " + file + " (" + dims +
                                               " voxels) along " + "xyz"[a]);
    for (size_t a = 0; a < 3; ++a)
      if (b.size[a] < 2 * C)
        return make_error(Errc::bad_input, tag + ".sample.box: " + box_string(b) + " is smaller than two cubes (" +
                                               std::to_string(2 * C) + " voxels) along " + "xyz"[a]);
    return {};
  }
  for (size_t a = 0; a < 3; ++a)
    if (d[a] < 2 * C && !may_use_solid)
      return make_error(Errc::bad_input,
                        tag + ": the sample volume " + file + " is " + dims + " voxels, smaller than two cubes (" +
                            std::to_string(2 * C) + " voxels) along " + "xyz"[a] + "; lower cube_size to at most " +
                            std::to_string(std::max<int64_t>(1, d[a] / 2)) + " or give a larger sample volume");
  return {};
}

Status load_inputs(const Recipe& recipe, Inputs& in, int max_dim) {
  std::vector<std::string> problems;
  // The scan and its labels are read side by side: each is one file inflated on one core.
  std::future<Result<LabelVolume>> labels_read;
  if (!recipe.labels.empty()) labels_read = std::async(std::launch::async, [&] { return read_labels(recipe.labels); });
  auto vol = read_volume(recipe.volume);
  auto lab = labels_read.valid() ? labels_read.get() : Result<LabelVolume>(LabelVolume{});
  if (!vol.ok()) return vol.error();
  in.volume = std::move(*vol);
  if (in.volume.channels != 1)
    return make_error(Errc::bad_input, "volume: " + recipe.volume + " has " + std::to_string(in.volume.channels) +
                                           " channels; the pack stores a scalar volume");
  minmax(in.volume, in.vmin, in.vmax);
  if (!recipe.labels.empty()) {
    if (!lab.ok()) return lab.error();
    in.labels = std::move(*lab);
    if (auto s = check_same_grid(in.volume.grid, recipe.volume, in.labels.grid, recipe.labels); !s.ok()) return s;
  }
  in.level = downsample_factors(in.volume.grid, max_dim);
  if (in.level != std::array<int64_t, 3>{1, 1, 1}) {
    in.volume = downsample(in.volume, in.level);
    minmax(in.volume, in.vmin, in.vmax);
    if (!in.labels.labels.empty()) in.labels = downsample_labels(in.labels, in.level);
  }
  if (!recipe.labels.empty()) {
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
    in.object_moments.assign(recipe.objects.size(), {});
    for (size_t v = 0; v < in.labels.labels.size(); ++v) {
      const int32_t l = in.labels.labels[v];
      if (l > 0) {
        seen[size_t(l)] = 1;
        in.object_of_voxel[v] = lut[size_t(l)];
        if (lut[size_t(l)]) in.object_moments[lut[size_t(l)] - 1u].add(in.volume.data[v]);
      } else {
        in.object_of_voxel[v] = 0;
      }
    }
    for (size_t i = 0; i < recipe.objects.size(); ++i)
      for (int32_t l : recipe.objects[i].labels)
        if (l > max_label || !seen[size_t(l)])
          problems.push_back(object_tag(recipe, i) + ": label " + std::to_string(l) + " is absent from " +
                             recipe.labels);
  }
  for (size_t i = 0; i < recipe.objects.size(); ++i) {
    const ObjectSpec& o = recipe.objects[i];
    const std::string field = object_tag(recipe, i) + ".sample";
    if (!o.sample.volume.empty() && !in.other_volumes.count(o.sample.volume)) {
      auto v = read_volume(o.sample.volume);
      if (!v.ok()) return make_error(v.error().code, field + ".volume: " + v.error().message);
      in.other_volumes.emplace(o.sample.volume, std::move(*v));
    }
    if (!o.sample.labels.empty() && !in.other_labels.count(o.sample.labels)) {
      auto l = read_labels(o.sample.labels);
      if (!l.ok()) return make_error(l.error().code, field + ".labels: " + l.error().message);
      in.other_labels.emplace(o.sample.labels, std::move(*l));
    }
    if (!o.sample.labels.empty())
      if (auto s = check_same_grid(in.other_volumes.at(o.sample.volume).grid, o.sample.volume,
                                   in.other_labels.at(o.sample.labels).grid, o.sample.labels);
          !s.ok())
        return make_error(s.error().code, field + ".labels: " + s.error().message);
  }
  if (!problems.empty()) {
    std::string msg = std::to_string(problems.size()) + " problem(s):";
    for (const auto& p : problems) msg += "\n  " + p;
    return make_error(Errc::bad_input, msg);
  }
  for (size_t i = 0; i < recipe.objects.size(); ++i) {
    const ObjectSpec& o = recipe.objects[i];
    if (auto s = check_sample(recipe, i, in); !s.ok()) return s;
    const bool searched = o.cubes_from_pack.empty() && o.sample.kind != SampleSpec::Kind::box;
    const std::string& sample_path = o.sample.volume.empty() ? recipe.volume : o.sample.volume;
    if (searched && !in.sample_cells.count(sample_path))
      in.sample_cells.emplace(sample_path, std::make_unique<SampleCells>());
    if (o.cubes_from_pack.empty() && !in.robust_ranges.count(sample_path)) {
      const Volume& sv = o.sample.volume.empty() ? in.volume : in.other_volumes.at(o.sample.volume);
      if (sv.channels == 1) in.robust_ranges[sample_path] = robust_range(sv.data);
    }
    if (o.cubes_from_pack.empty() && o.example) {
      auto& shared = in.shared_examples[example_key(*o.example)];
      if (!shared) shared = std::make_unique<SharedExample>();
      ++shared->objects_left;
    }
  }
  // Past the checks the recipe's labels serve only objects sampled by a label of the scan's; the
  // others read the objects per voxel. At full size the labels are hundreds of megabytes.
  const bool label_samples = std::any_of(recipe.objects.begin(), recipe.objects.end(), [](const ObjectSpec& o) {
    return o.sample.volume.empty() && o.sample.kind == SampleSpec::Kind::label;
  });
  if (!label_samples) std::vector<int32_t>().swap(in.labels.labels);
  return {};
}

Result<std::map<std::string, uint64_t>> hash_inputs(const Recipe& recipe) {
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
  std::map<std::string, uint64_t> hashes;
  for (const std::string& f : files) {
    auto h = hash_file(f);
    if (!h.ok()) return h.error();
    hashes[f] = *h;
  }
  return hashes;
}

// Hash of what determines an object's cubes: its input files, cube settings, shared settings,
// and the version of the algorithms that made them (a rebake after an upgrade must not keep cubes
// of an older synthesis or colour transfer).
uint64_t object_input_hash(const Recipe& recipe, const ObjectSpec& o, const Inputs& in) {
  json key;
  key["algorithms"] = kCubeAlgorithmsVersion;
  key["object"] = json::parse(o.cube_settings_json);
  key["settings"] = json::parse(recipe.settings_json);
  key["name"] = o.name;  // the per-object seed derives from the name
  auto h = [&](const std::string& f) { return f.empty() ? std::string() : hex64(in.file_hashes.at(f)); };
  if (!o.cubes_from_pack.empty()) {
    key["cubes_from"] = h(o.cubes_from_pack);
  } else {
    key["volume"] = h(o.sample.volume.empty() ? recipe.volume : o.sample.volume);
    key["labels"] = h(o.sample.labels.empty() ? (o.sample.volume.empty() ? recipe.labels : "") : o.sample.labels);
    if (o.example) key["example"] = h(o.example->image) + h(o.example->mask);
  }
  if (in.level != std::array<int64_t, 3>{1, 1, 1}) key["level"] = in.level;  // a smaller level's samples differ
  const std::string s = key.dump();
  return xxhash64(s.data(), s.size(), 0x4C494D4E);
}

// --- stage 2: per object ---
// The object's sample region is its own voxels of the recipe's scan (sample_region's third case).
bool region_is_object(const Recipe& recipe, size_t index, const Inputs& in) {
  const ObjectSpec& o = recipe.objects[index];
  return o.sample.volume.empty() && !in.object_of_voxel.empty() && o.sample.kind != SampleSpec::Kind::label &&
         !o.by_value_range && index < in.object_moments.size();
}

// The region the sample is searched in, on the sample volume's grid.
void sample_region(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv,
                   std::vector<uint8_t>& region) {
  const ObjectSpec& o = recipe.objects[index];
  region.resize(size_t(sv.grid.voxel_count()));  // voxels, not floats (RGB has 3 per voxel)
  const bool own_volume = o.sample.volume.empty();
  const LabelVolume* labels = sample_labels(recipe, index, in);
  if (o.sample.kind == SampleSpec::Kind::label) {
    for (size_t v = 0; v < region.size(); ++v) region[v] = labels && labels->labels[v] == o.sample.label;
  } else if (o.by_value_range && sv.channels == 1) {
    for (size_t v = 0; v < region.size(); ++v) region[v] = sv.data[v] >= o.value_lo && sv.data[v] <= o.value_hi;
  } else if (own_volume && labels) {
    for (size_t v = 0; v < region.size(); ++v) region[v] = in.object_of_voxel[v] == index + 1;
  } else if (labels) {
    const std::set<int32_t> mine(o.labels.begin(), o.labels.end());
    for (size_t v = 0; v < region.size(); ++v) region[v] = mine.count(labels->labels[v]) != 0;
  } else {
    std::fill(region.begin(), region.end(), uint8_t(1));  // another volume without labels (or RGB): all of it
  }
}

// The auto sample: the whole volume searched for the box whose features best match the example
// (or, without one, the object's own region), preferring the region (sample_select.cpp).
SampleChoice select_sample(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv, float lo, float hi,
                           const Image* example, std::span<const uint8_t> region) {
  const ObjectSpec& o = recipe.objects[index];
  SampleCells& shared = *in.sample_cells.at(o.sample.volume.empty() ? recipe.volume : o.sample.volume);
  tbb::collaborative_call_once(shared.once, [&] {
    const auto t = Clock::now();
    shared.cells = build_volume_cells(feature_field(sv, lo, hi));
    shared.seconds = seconds_since(t);
  });
  TextureFeatures target;
  if (example)
    target = features_of_image(*example);
  else if (std::find(region.begin(), region.end(), uint8_t(1)) != region.end())
    target = features_of_region(shared.cells.field, region);
  else
    target = features_of_box(shared.cells.field, Box{{0, 0, 0}, sv.grid.dims});
  SampleSearch options;
  options.cube_size = o.cube_size;
  return search_sample(shared.cells, region, target, options);
}

Result<Image> load_example_full(const ExampleSpec& e);

Result<Image> load_example(const ExampleSpec& e, int max_pixels) {
  auto loaded = load_example_full(e);
  if (!loaded.ok()) return loaded;
  return shrink_example(std::move(*loaded), max_pixels);  // subsampled: keeps the colour sigmas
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
      std::copy_n(img->rgb.begin() + (ptrdiff_t(y + r) * img->width + x) * 3, size_t(w) * 3,
                  c.rgb.begin() + ptrdiff_t(r) * w * 3);
    return c;
  }
  if (!e.mask.empty()) {
    auto m = read_mask_image(e.mask, img->width, img->height);
    if (!m.ok()) return m.error();
    img->mask = std::move(*m);
  }
  return img;
}

Result<Volume> transfer_from_example(const Volume& source, const Image& example, const TransferOptions& options,
                                     SharedExample& shared, TransferReport& report) {
  auto colours = shared.colours.get([&] { return fit_example_colours(example, options); });
  if (!colours.ok()) return colours.error();
  return transfer_colors(source, {}, **colours, options, &report);
}

Status bake_object(const Recipe& recipe, size_t index, const Inputs& in, ObjectWork& w) {
  const ObjectSpec& o = recipe.objects[index];
  const std::string tag = object_tag(recipe, index);
  const Volume& sv = o.sample.volume.empty() ? in.volume : in.other_volumes.at(o.sample.volume);
  float slo = in.vmin, shi = in.vmax;
  if (!o.sample.volume.empty()) minmax(sv, slo, shi);

  auto t = Clock::now();
  std::optional<Image> example;
  std::optional<WorkingExample> working;  // for solids
  std::string working_error;
  if (o.example) {
    auto full = load_example_full(*o.example);
    if (!full.ok()) return make_error(full.error().code, tag + ".example: " + full.error().message);
    if (o.sample.source != SampleSpec::Source::scan) {
      auto we = working_example(*full, *o.example, in.volume.grid);
      if (we.ok())
        working = std::move(*we);
      else
        working_error = we.error().message;
    }
    example = shrink_example(std::move(*full), recipe.settings.example_pixels);  // subsampled: keeps the colour sigmas
  }
  w.report.example_seconds = seconds_since(t);
  t = Clock::now();
  SharedExample* shared = o.example ? in.shared_examples.at(example_key(*o.example)).get() : nullptr;
  struct Done {  // this object no longer needs what it shares with others, however it ends
    SharedExample* shared;
    ~Done() {
      if (shared) shared->object_done();
    }
  } done{shared};

  w.sample_volume = o.sample.volume.empty() ? recipe.volume : o.sample.volume;
  const auto range = sv.channels == 1 ? in.robust_ranges.at(w.sample_volume) : std::array<float, 2>{0, 1};
  std::vector<uint8_t> region;  // where the sample box is searched: made where it is needed
  std::optional<double> contrast;
  if (region_is_object(recipe, index, in)) {  // the sums made at load
    if (in.object_moments[index].count > 0)
      contrast = texture_contrast_from(in.object_moments[index], range[0], range[1]);
  } else {
    region = in.region_buffers->take();
    sample_region(recipe, index, in, sv, region);
    contrast = region_contrast(sv, region, range);
  }
  const bool alone = example_alone(o, contrast, sv.channels == 1, working.has_value());

  const int64_t C = o.cube_size;
  Box box = sample_box(o, in);  // inside the volume and large enough: check_sample
  Volume sample;
  if (!alone) {
    if (o.sample.kind != SampleSpec::Kind::box) {
      if (region.empty()) {
        region = in.region_buffers->take();
        sample_region(recipe, index, in, sv, region);
      }
      const SampleChoice choice = select_sample(recipe, index, in, sv, slo, shi, example ? &*example : nullptr, region);
      if (choice.box.voxel_count() == 0 && !working)  // check_sample refused such volumes unless a solid may serve
        return make_error(Errc::bad_input, tag + ": the sample volume is smaller than two cubes on an axis" +
                                               (working_error.empty() ? "" : "; " + working_error));
      box = choice.box;
      w.report.sample_distance = choice.distance, w.report.sample_inside = choice.inside,
      w.report.sample_pass = choice.pass;
    }
    // Cubic voxels: the pack's lookup is metric, so a box of anisotropic voxels would be stretched.
    sample = resample_isotropic(crop(sv, box), 2 * C);
  }
  if (!region.empty()) in.region_buffers->give(std::move(region));
  w.report.sample = alone ? Box{} : box;
  w.report.select_seconds = seconds_since(t);
  t = Clock::now();

  w.report.texture_contrast =
      contrast ? *contrast : texture_contrast(sample.data, range[0], range[1]);  // an empty region: the box's
  auto source =
      alone ? Result<SampleSpec::Source>(SampleSpec::Source::example)
            : choose_texture_source(o, sample, w.report.texture_contrast, example.has_value(), working.has_value());
  if (!source.ok()) return make_error(source.error().code, tag + ".sample: " + source.error().message + working_error);
  w.report.texture_source = *source == SampleSpec::Source::example  ? "example"
                            : *source == SampleSpec::Source::guided ? "guided"
                                                                    : "scan";
  if (*source != SampleSpec::Source::scan) {
    const uint64_t seed = derive_seed(recipe.settings.seed, xxhash64(o.name.data(), o.name.size()) ^ 0x501D);
    const Status made =
        make_solid_sample(*source, *working, *shared, *example, recipe, o, in.volume.grid, seed, sample, w);
    if (!made.ok()) return make_error(made.error().code, tag + ": " + made.error().message);
  } else if (example) {
    TransferOptions to;
    to.threshold = recipe.settings.threshold;
    to.max_clusters = recipe.settings.max_clusters;
    TransferReport tr;
    auto rgb = transfer_from_example(sample, *example, to, *shared, tr);
    if (!rgb.ok()) return make_error(rgb.error().code, tag + ": colour transfer: " + rgb.error().message);
    w.transfer_clusters = int(tr.example.clusters.size());
    sample = std::move(*rgb);
  }
  w.report.transfer_seconds = seconds_since(t) - w.report.solid_seconds;
  t = Clock::now();
  CubeSynthesisOptions co;
  co.cube_size = int(C);
  co.colours = recipe.settings.colours;
  co.seed = derive_seed(recipe.settings.seed, xxhash64(o.name.data(), o.name.size()));
  auto mode = parse_edge_mode(recipe.settings.edges);
  if (!mode.ok()) return mode.error();
  co.edges = *mode;
  auto set = synthesize_cubes(sample, co);
  if (!set.ok()) return make_error(set.error().code, tag + ": cube synthesis: " + set.error().message);
  if (set->channels == 1) set->value_min = slo, set->value_max = shi;  // keep greys comparable between objects
  auto block = quantize_cubes(*set);
  if (!block.ok()) return make_error(block.error().code, tag + ": " + block.error().message);
  w.cubes = std::move(*block);
  w.report.cubes_seconds = seconds_since(t);
  w.report.source = "baked";
  return {};
}

}  // namespace limner::detail
