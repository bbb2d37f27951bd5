// Pieces of the bake shared by its translation units (not public).
#pragma once

#include <tbb/collaborative_call_once.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "limner/color_transfer.h"
#include "limner/cubes.h"
#include "limner/pack.h"
#include "limner/pack_format.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "limner/result.h"
#include "limner/solid.h"
#include "limner/volume.h"

namespace limner::detail {

// The cube sets of the objects of an existing pack, by object name.
struct PackedObject {
  pack::ObjectParams params{};
  CubeBlock cubes;
  std::string texture_source;  // META's, empty if it has none
};
Result<std::map<std::string, PackedObject>> read_packed_objects(const std::string& path);

// ---- bake stages (bake_stages.cpp) ----
// The feature cells of one sample volume, built by the first object that searches it (objects
// waiting for them join the parallel build).
struct SampleCells {
  tbb::collaborative_once_flag once;
  VolumeCells cells;
  double seconds = 0;
};

// What the objects with one example share, made by the first object that needs it (objects
// waiting for it join the work) and let go after the last: the example's colour clusters, and
// its preparation for solid synthesis, unguided [0] and guided [1].
// A result made by the first task that asks (with `make`, returning Result<T>), or its error.
template <class T>
struct MadeOnce {
  tbb::collaborative_once_flag once;
  std::optional<T> value;
  Error error;
  template <class Make>
  Result<const T*> get(Make&& make) {
    tbb::collaborative_call_once(once, [&] {
      auto made = make();
      if (made.ok())
        value = std::move(*made);
      else
        error = made.error();
    });
    if (!value) return error;
    return &*value;
  }
};

struct SharedExample {
  MadeOnce<ExampleColours> colours;
  MadeOnce<std::shared_ptr<const PreparedExample>> prepared[2];
  std::atomic<int> objects_left{0};
  void object_done() {
    if (--objects_left > 0) return;
    colours.value.reset();
    prepared[0].value.reset(), prepared[1].value.reset();
  }
};
// transfer_colors(source, {}, example, options) with the example's clusters from `shared`.
Result<Volume> transfer_from_example(const Volume& source, const Image& example, const TransferOptions& options,
                                     SharedExample& shared, TransferReport& report);
// Examples with the same key give the same working example and so the same preparation.
std::string example_key(const ExampleSpec& e);

// Region buffers (a byte per voxel) the object tasks hand on to one another: filling one costs
// less than the page faults of a fresh one.
struct RegionBuffers {
  std::mutex mutex;
  std::vector<std::vector<uint8_t>> free;
  std::vector<uint8_t> take() {
    const std::lock_guard lock(mutex);
    if (free.empty()) return {};
    std::vector<uint8_t> b = std::move(free.back());
    free.pop_back();
    return b;
  }
  void give(std::vector<uint8_t> b) {
    const std::lock_guard lock(mutex);
    free.push_back(std::move(b));
  }
};

// Everything loaded once and shared read-only by the object tasks.
struct Inputs {
  Volume volume;
  LabelVolume labels;                     // empty labels = unsegmented
  std::vector<uint16_t> object_of_voxel;  // 0 = background, i + 1 = object i (segmented)
  std::map<std::string, uint64_t> file_hashes;
  std::map<std::string, Volume> other_volumes;  // sample volumes other than the recipe's
  std::map<std::string, LabelVolume> other_labels;
  std::map<std::string, std::unique_ptr<SampleCells>> sample_cells;       // by sample volume path (auto objects)
  std::map<std::string, std::unique_ptr<SharedExample>> shared_examples;  // by example_key (solid objects)
  std::map<std::string, std::array<float, 2>> robust_ranges;  // robust_range of each scalar sample volume, by path
  std::vector<RegionMoments> object_moments;  // per object, the scan's values over its labels (segmented)
  std::unique_ptr<RegionBuffers> region_buffers = std::make_unique<RegionBuffers>();
  float vmin = 0, vmax = 0;
  std::array<int64_t, 3> level{1, 1, 1};  // the scan and labels downsampled by these factors (--max-dim)
};

struct ObjectWork {
  ObjectReport report;
  CubeBlock cubes;
  int transfer_clusters = 0;  // example clusters (0 = no colour transfer)
  std::string sample_volume;
  // The render scale where the recipe sets none: 0 = the scan sample's (a texel is half a voxel);
  // solids set solid_render_scale, and a reused object baked at that scale keeps it.
  float default_render_scale = 0;
};

std::string object_tag(const Recipe& r, size_t i);
void minmax(const Volume& v, float& lo, float& hi);
// Reads the volumes and labels; every recipe label must occur (all missing ones are listed).
Status load_inputs(const Recipe& recipe, Inputs& in, int max_dim = 0);
// xxhash64 of every input file (the scan, labels, sample volumes, examples, texture packs).
Result<std::map<std::string, uint64_t>> hash_inputs(const Recipe& recipe);
// Hash of what determines an object's cubes: its input files, cube settings, shared settings.
uint64_t object_input_hash(const Recipe& recipe, const ObjectSpec& o, const Inputs& in);
// The example image as the bake uses it (cropped or masked, shrunk to at most max_pixels).
Result<Image> load_example(const ExampleSpec& e, int max_pixels);
// The region the sample is searched in, on the sample volume's grid (one byte per voxel).
// Every byte of `region` is written (its old contents do not matter).
void sample_region(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv,
                   std::vector<uint8_t>& region);
// `auto` sample selection of object `index` over its sample volume `sv` (values normalised by
// [lo, hi]); `example` null = match the object's own region.
SampleChoice select_sample(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv, float lo, float hi,
                           const Image* example, std::span<const uint8_t> region);
// Example, sample selection, colour transfer and cube synthesis of object `index`.
Status bake_object(const Recipe& recipe, size_t index, const Inputs& in, ObjectWork& w);

// ---- the sample synthesized from the example (solid_sample.cpp, docs/solid.md) ----
// The example as solid synthesis takes it: box-shrunk by `factor` so that its features are a
// few pixels wide (or as example.pixel_mm asks), at most 256 pixels on its longer side.
struct WorkingExample {
  Image image;
  int factor = 1;                 // pixels of the given example per working pixel
  double correlation_length = 0;  // of the given example's luma, in its pixels
};
Result<WorkingExample> working_example(const Image& full, const ExampleSpec& spec, const VolumeGrid& grid);
// A periodic RGB solid of side^3 voxels (guided_by null), or guided by a recoloured scan sample
// (its l channel) on that sample's grid, whose sides must be multiples of 4.
// `shared` keeps the prepared example for the other objects that use it.
Result<Volume> example_solid(const WorkingExample& ex, int64_t side, uint64_t seed, const Volume* guided_by,
                             SharedExample& shared, SolidReport& report);
int64_t solid_side(int cube_size);  // 4 cubes, within 32..128
// The central box of `v` whose sides are multiples of 4, at most max_side.
Volume crop_for_solid(const Volume& v, int64_t max_side);
float lookup_unit_mm(const VolumeGrid& g);
// texture_contrast of the object's region in its sample volume (1 for colour volumes), over the
// volume's robust range; none where the region is empty (the sample box then stands for it).
std::optional<double> region_contrast(const Volume& sv, std::span<const uint8_t> region, std::array<float, 2> range);
// The source is the example alone whatever the sample box: asked for, or "auto" where the
// region's own contrast (known) is below kTextureContrastThreshold in a scalar scan. No box need
// be searched then (choose_texture_source agrees).
bool example_alone(const ObjectSpec& o, std::optional<double> contrast, bool scalar_scan, bool has_working_example);
// Where the object's texture comes from (SampleSpec::Source, never automatic). "auto" takes the
// example's solid where the scalar scan's contrast is below kTextureContrastThreshold, the solid
// guided by the scan where it is not, and the scan's own sample for colour samples, value-range
// objects and examples too small for a solid. An explicit solid without a usable example is an error.
Result<SampleSpec::Source> choose_texture_source(const ObjectSpec& o, const Volume& scan_sample, double contrast,
                                                 bool has_example, bool has_working_example);
// Replaces `sample` (the scan's) by the solid: from the example alone, or guided by `sample`
// recoloured from `example` (Eq. 1-3). Fills the report's solid fields.
Status make_solid_sample(SampleSpec::Source source, const WorkingExample& working, SharedExample& shared,
                         const Image& example, const Recipe& recipe, const ObjectSpec& o, const VolumeGrid& pack_grid,
                         uint64_t seed, Volume& sample, ObjectWork& w);
// Volume voxels per cube edge: the recipe's render_scale, else from example.pixel_mm (a working
// pixel per texel), else half a voxel per texel.
float effective_render_scale(const ObjectSpec& o, const VolumeGrid& grid, float default_scale = 0);
// The default render scale of cubes made from a solid (docs/solid.md, "Scale").
float solid_render_scale(int cube_size);

// ---- after the cubes: the shared tiling and the object table (bake_layout.cpp) ----
// Every atlas slot keeps a 1-texel gutter of the tiling neighbours' texels (SPEC.md ATLS).
inline constexpr int kAtlasGutter = 1;
// Baked packs turn the tiling's lattice (SPEC.md "Texture lookup"); solids are turned back to
// match before their cubes are made (solid_sample.cpp), so both read this one switch.
inline constexpr bool kBakeObliqueTiling = true;

// SVOL's bytes in the narrowest exact element type (volume_encoding.cpp): u8 or u16 for integral
// volumes whose range fits, with an offset (SVOL params[0]) where the values lie outside the type
// (a CT's negative Hounsfield units), else f32.
struct EncodedVolume {
  uint8_t element_type = pack::kElemF32;
  std::vector<std::byte> bytes;
  float min = 0, max = 0;
  int32_t offset = 0;  // SVOL params[0]
};
EncodedVolume encode_volume(std::span<const float> values);

struct SharedTiling {
  std::array<uint32_t, 3> dims{};  // cells covering the volume at the finest object's scale
  bool oblique = false;            // the lattice is turned (TILE params[4], SPEC.md "Texture lookup")
  float cell_voxels = 1;           // that scale: lookup units (the voxels' mean edge) per cell edge
  uint64_t seed = 0;
  int colours = 2;  // the recipe's settings.colours, shared by every cube set
  int slot = 1;     // atlas slot edge: the largest cube plus its gutters
  std::vector<uint8_t> cells;
};
Result<SharedTiling> make_shared_tiling(const Recipe& recipe, const Inputs& in, std::span<const ObjectWork> work);

// The VIEW section of the new pack: the previous pack's views (the --out pack being replaced, or
// --reuse) with the recipe's, a recipe view replacing a previous one of its name. Unchanged and
// naming only objects the bake still has, the previous section is copied byte for byte.
struct CarriedViews {
  std::optional<pack::SectionEntry> stored_entry;  // copy this section as stored
  std::vector<std::byte> stored_bytes;
  std::string json;                   // else write this (empty: no VIEW section)
  std::vector<std::string> warnings;  // objects a view names that the bake removed
};
Result<CarriedViews> carry_views(const Recipe& recipe, const std::string& previous_pack);

// The OBJS records and the OTFN tables (settings.opacity_entries entries per object).
struct ObjectTables {
  std::vector<pack::ObjectParams> records;
  int entries = 0;
  std::vector<float> opacity;  // entries x objects, entry fastest
};
// Also sets each object's report.region_voxels.
ObjectTables make_object_tables(const Recipe& recipe, const Inputs& in, std::span<ObjectWork> work);
std::vector<float> opacity_ramp(const ObjectSpec& o, std::span<const float> region_values, float vmin, float vmax,
                                int entries, float& p_lo, float& p_hi);

}  // namespace limner::detail
