// An unsegmented pack built in memory from a NIfTI-1 u8 volume (the engine CT), with value-range
// objects and either procedural cubes or the atlas of a cube pack made by `limner-bake cubes`.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "limner/result.h"

namespace limner::bench {

struct EnginePackOptions {
  std::string volume_path;                             // .nii or .nii.gz, datatype u8
  std::string cube_pack;                               // optional: take ATLS (and its k) from this pack
  float ramp_lo = 80, ramp_hi = 255, ramp_max = 0.5f;  // opacity ramp in raw values
};

Result<std::vector<std::byte>> make_engine_pack(const EnginePackOptions& options);

}  // namespace limner::bench
