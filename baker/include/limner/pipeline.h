// The bake pipeline: recipe in, one illustration pack out (docs/pipeline.md).
// Stages: load inputs, select samples (limner/sample_select.h, baker/src/select/), colour transfer + cube synthesis per
// object (in parallel), shared tiling, pack assembly (atomic write).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "limner/mask_codec.h"
#include "limner/pack.h"
#include "limner/recipe.h"
#include "limner/result.h"
#include "limner/sample_select.h"
#include "limner/volume.h"

namespace limner {

// ---- limner-bake upgrade (baker/src/pipeline/upgrade.cpp) ----
// A 1.0 / 1.1 pack as a validated 1.2 pack: MASK rewritten per object, LABL, GRAD and BRCK
// added (with `codec`), every other section's entry and bytes copied unchanged.
Result<std::vector<std::byte>> upgrade_pack_memory(const PackReader& old, pack::Codec codec);

struct UpgradeOptions {
  bool force = false;  // replace an existing output
};
struct UpgradeReport {
  uint64_t old_bytes = 0, new_bytes = 0;
  std::vector<std::string> written;  // the sections made anew (FourCCs)
  std::vector<std::string> dropped;  // the old sections the new pack leaves out (GRAD: derived now)
};
// Nothing is written unless the whole upgraded pack validates; the output appears atomically.
Result<UpgradeReport> upgrade_pack(const std::string& in, const std::string& out, const UpgradeOptions& options);

// ---- the bake ----
struct BakeOptions {
  std::string out;                            // target pack path
  std::string reuse;                          // previous pack to reuse cubes from; empty = `out` if it exists
  bool force = false;                         // overwrite `out`
  int threads = 0;                            // 0 = all cores
  int max_dim = 0;                            // > 0: a smaller level, no axis over max_dim voxels
  bool progress = true;                       // bars on a terminal, one line per stage otherwise
  bool quiet = false;                         // no stage lines at all (tests)
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. by SIGINT) to stop: Errc::cancelled
};

struct ObjectReport {
  std::string name;
  uint32_t label = 0;  // mask label in the pack
  uint64_t input_hash = 0;
  std::string source;          // "baked", "reused", "cubes_from"
  Box sample;                  // the sample box used (baked objects)
  double sample_distance = 0;  // auto: feature distance of the box to the target
  double sample_inside = 0;    // auto: fraction of the box inside the object's region
  int sample_pass = 0;         // auto: 1 = mostly inside the region, 2 = whole dataset
  int64_t region_voxels = 0;
  std::string texture_source;   // baked: "scan", "example" or "guided" (docs/solid.md)
  double texture_contrast = 0;  // of the object's scan region, texture_contrast() (1: a colour sample)
  float render_scale = 0;       // as baked (effective_render_scale)
  int example_factor = 0;       // solids: given example pixels per working pixel
  double example_pixel_mm = 0;  // solids: one given example pixel on the object, in mm
  double solid_seconds = 0;     // solids: synthesis
  double seconds = 0;           // all of it; split below
  double select_seconds = 0, example_seconds = 0, transfer_seconds = 0, cubes_seconds = 0;
};

struct BakeReport {
  std::vector<ObjectReport> objects;
  std::vector<std::pair<std::string, double>> stage_seconds;  // in order
  uint64_t pack_bytes = 0;
  uint64_t atlas_bytes = 0;               // raw RGBA texels of all cube sets
  uint64_t full_texture_bytes = 0;        // the same textures at full volume resolution (RGBA8)
  uint64_t volume_bytes = 0;              // raw scalar volume as stored in the pack
  std::array<int64_t, 3> dims{};          // the pack's volume grid
  std::array<int64_t, 3> level{1, 1, 1};  // source voxels per pack voxel on each axis (--max-dim)
  std::vector<std::string> warnings;      // e.g. a carried view names an object the bake removed
};

// Bakes `recipe` into options.out. Never leaves a partial pack at options.out.
Result<BakeReport> bake(const Recipe& recipe, const BakeOptions& options);

// xxHash64 of a file's contents (streamed).
Result<uint64_t> hash_file(const std::string& path);

}  // namespace limner
