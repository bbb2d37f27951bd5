// Pieces of the bake shared by its translation units (not public).
#pragma once

#include <tbb/collaborative_call_once.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "limner/cubes.h"
#include "limner/pack.h"
#include "limner/pack_format.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "limner/result.h"
#include "limner/volume.h"

namespace limner::detail {

// The cube sets of the objects of an existing pack, by object name.
struct PackedObject {
  pack::ObjectParams params{};
  CubeBlock cubes;
};
Result<std::map<std::string, PackedObject>> read_packed_objects(const std::string& path);

// The BNDY section (smooth outlines, SPEC.md) from the object of each voxel; skipped (ok) when
// there are more objects than its 8-bit object channel holds.
Status add_boundary_field(PackWriter& writer, const std::array<int64_t, 3>& dims, const std::array<float, 3>& spacing,
                          const std::vector<uint16_t>& object_of_voxel, size_t object_count, pack::Codec codec);

// The scalar volume as the SVOL section stores it.
struct EncodedVolume {
  uint8_t element_type = pack::kElemF32;
  std::vector<std::byte> bytes;
  float min = 0, max = 0;
};
EncodedVolume encode_volume(const Volume& volume);

// ---- bake stages (bake_stages.cpp) ----
// The feature cells of one sample volume, built by the first object that searches it (objects
// waiting for them join the parallel build).
struct SampleCells {
  tbb::collaborative_once_flag once;
  VolumeCells cells;
  double seconds = 0;
};

// Everything loaded once and shared read-only by the object tasks.
struct Inputs {
  Volume volume;
  LabelVolume labels;                       // empty labels = unsegmented
  std::vector<uint16_t> object_of_voxel;    // 0 = background, i + 1 = object i (segmented)
  std::map<std::string, uint64_t> file_hashes;
  std::map<std::string, Volume> other_volumes;        // sample volumes other than the recipe's
  std::map<std::string, LabelVolume> other_labels;
  std::map<std::string, std::unique_ptr<SampleCells>> sample_cells;  // by sample volume path (auto objects)
  float vmin = 0, vmax = 0;
};

struct ObjectWork {
  ObjectReport report;
  pack::ObjectParams params{};
  CubeBlock cubes;
  int transfer_clusters = 0;  // example clusters (0 = no colour transfer)
  std::string sample_volume;
  std::array<float, 256> opacity{};
};

std::string object_tag(const Recipe& r, size_t i);
void minmax(const Volume& v, float& lo, float& hi);
// Reads the volumes and labels; every recipe label must occur (all missing ones are listed).
Status load_inputs(const Recipe& recipe, Inputs& in);
Status hash_inputs(const Recipe& recipe, Inputs& in);
// Hash of what determines an object's cubes: its input files, cube settings, shared settings.
uint64_t object_input_hash(const Recipe& recipe, const ObjectSpec& o, const Inputs& in);
std::array<float, 256> opacity_ramp(const ObjectSpec& o, std::span<const float> region_values, float vmin, float vmax,
                                    float& p_lo, float& p_hi);
// The example image as the bake uses it (cropped or masked, shrunk to at most max_pixels).
Result<Image> load_example(const ExampleSpec& e, int max_pixels);
// The region the sample is searched in, on the sample volume's grid (one byte per voxel).
std::vector<uint8_t> sample_region(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv);
// `auto` sample selection of object `index` over its sample volume `sv` (values normalised by
// [lo, hi]); `example` null = match the object's own region.
SampleChoice select_sample(const Recipe& recipe, size_t index, const Inputs& in, const Volume& sv, float lo,
                           float hi, const Image* example);
// Example, sample selection, colour transfer and cube synthesis of object `index`.
Status bake_object(const Recipe& recipe, size_t index, const Inputs& in, ObjectWork& w);

}  // namespace limner::detail
