// Shared pieces of the volume readers: each format adapter decodes into RawVoxels (native-endian
// bytes of the stored type); volume_io.cpp converts them to float volumes or integer labels.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "limner/result.h"
#include "limner/volume.h"

namespace limner::io {

struct RawVoxels {
  VolumeGrid grid;
  VoxelType type = VoxelType::u8;
  int channels = 1;                 // 3 only for rgb8
  std::vector<uint8_t> bytes;       // voxel_count * channels * voxel_type_size(type), native endian
  double slope = 1.0, inter = 0.0;  // physical = slope * stored + inter (NIfTI scl_*)
};

size_t voxel_type_size(VoxelType t);
std::string file_name(const std::string& path);  // last path component, for messages
bool ends_with(const std::string& s, const std::string& suffix);
Error file_error(const std::string& path, const std::string& what);  // "name: what" (bad_input)
Status check_readable(const std::string& path);
// Writes through a temporary file beside `path` and renames it over `path` when write() succeeds.
// The temporary keeps the target's extensions (".nii.gz") so libraries pick the same encoding.
template <class WriteFn>
Status write_atomically(const std::string& path, WriteFn&& write);
std::string temporary_path_for(const std::string& path);
Status commit_temporary(const std::string& temporary, const std::string& path);

// Grid sanity shared by the readers: positive dims, overflow-safe voxel count.
Status check_dims(const std::string& path, const std::array<int64_t, 3>& dims);
// Spacing from the affine's column norms (falls back to 1 for degenerate columns).
std::array<float, 3> spacing_from_affine(const std::array<std::array<double, 4>, 3>& affine);

// Truncation checks (complete_read.cpp): "name: truncated: got G of E bytes (what)".
Error truncated_error(const std::string& path, uint64_t got, uint64_t expected, const std::string& what);
// The file holds at least `expected` bytes.
Status check_file_holds(const std::string& path, uint64_t expected, const std::string& what = "");
// A gzip (or zlib) stream from byte `offset` to the end of the file: its decompressed size and
// whether it ended properly (the trailer is there).
struct GzipExtent {
  uint64_t bytes = 0;
  bool ended = false;
};
Result<GzipExtent> gzip_extent(const std::string& path, uint64_t offset);
// The stream decompresses to at least `expected` bytes and ends.
Status check_gzip_holds(const std::string& path, uint64_t offset, uint64_t expected, const std::string& what = "");

// A PNG reaches its IEND chunk, a JPEG its end-of-image marker (other formats pass).
Status check_image_holds(const std::string& path);
// An OpenVDB file reaches the end of every grid its descriptors promise.
Status check_vdb_holds(const std::string& path);

Result<RawVoxels> read_nifti(const std::string& path);
Result<RawVoxels> read_nrrd(const std::string& path);
Result<RawVoxels> read_raw_sidecar(const std::string& path);
Result<Volume> read_vdb(const std::string& path);

template <class WriteFn>
Status write_atomically(const std::string& path, WriteFn&& write) {
  const std::string temporary = temporary_path_for(path);
  Status status = write(temporary);
  if (!status.ok()) {
    std::remove(temporary.c_str());
    return status;
  }
  return commit_temporary(temporary, path);
}

}  // namespace limner::io
