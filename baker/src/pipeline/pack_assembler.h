// The last stage of the bake: the pack's sections from what the stages made, one member function
// per section, then the atomic write.
#pragma once

#include <functional>
#include <span>
#include <string>

#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "limner/progress.h"
#include "pipeline_internal.h"
#include "small_helpers.h"

namespace limner::detail {

// What the pack is made of: the recipe and the results of the stages before it (all read-only).
struct PackParts {
  const Recipe& recipe;
  const Inputs& in;
  std::span<const ObjectWork> work;
  const SharedTiling& tiling;
  const ObjectTables& tables;
  const CarriedViews& views;
  // The scan's floats (in.volume.data), let go once SVOL is encoded: after that the sections need
  // only its grid. Null keeps them.
  std::vector<float>* release_scan = nullptr;
};

class PackAssembler {
 public:
  // `stage_done` records the timing of a sub-stage (the outline field) like the bake's stages.
  using StageDone = std::function<void(const char* name, SteadyClock::time_point start)>;
  // `progress` (may be null) advances by the units of progress_units() as the sections are made.
  PackAssembler(const PackParts& parts, BakeReport& report, StageDone stage_done, Progress* progress = nullptr);
  static int64_t progress_units();

  // Every section but META, in pack order (the table kSections in pack_assembler.cpp).
  Status add_sections();
  // META last: it records the inputs, the objects and the timings of every stage before it.
  Status add_meta();
  Status write(const std::string& path) { return writer_.write_file(path); }

 private:
  struct Section {
    Status (PackAssembler::*add)();
    int progress_units;
  };
  static const Section kSections[];

  // One function per section; each adds nothing (ok) when the pack has no such section.
  Status add_volume();     // SVOL: the scalar volume, uploaded in place
  Status add_gpu_ready();  // LABL, GRAD, BRCK: what the GPU takes, so a player derives nothing
  Status add_mask();       // MASK: one OpenVDB level set per object (segmented recipes)
  Status add_boundary();   // BNDY: the smooth-outline field (segmented, <= 255 objects)
  Status add_tiling();     // TILE: the shared Wang tiling
  Status add_atlas();      // ATLS: every object's cube set with its gutters
  Status add_objects();    // OBJS: one ObjectParams record per object
  Status add_opacity();    // OTFN: one opacity table per object
  Status add_views();      // VIEW: the previous pack's named views and the recipe's

  Status add(uint32_t kind, const SectionShape& shape, std::span<const std::byte> bytes, pack::Codec codec) {
    return writer_.add(kind, 0, shape, bytes, codec);
  }
  // A rank-3 shape over the volume's grid.
  SectionShape volume_shape(uint8_t element_type, uint8_t channels = 1) const;

  const PackParts parts_;  // by value: a few references, and callers pass a temporary
  BakeReport& report_;
  StageDone stage_done_;
  Progress* progress_;
  PackWriter writer_;
  std::vector<std::byte> stored_volume_bytes_;  // SVOL as stored, for add_gpu_ready
  StoredVolume stored_volume_;
};

}  // namespace limner::detail
