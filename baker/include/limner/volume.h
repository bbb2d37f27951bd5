// In-memory volumes, label volumes and images used throughout the baker.
// Flat arrays, x fastest, explicit dims; readers and writers live in baker/src/io/.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "limner/result.h"

namespace limner {

enum class VoxelType : uint8_t { u8, i8, u16, i16, u32, i32, f32, f64, rgb8 };
const char* voxel_type_name(VoxelType t);

// Where a volume sits in space. dims in voxels, spacing in mm, affine maps voxel
// index (i,j,k,1) to scanner/world mm (NIfTI sform/qform, NRRD space directions).
struct VolumeGrid {
  std::array<int64_t, 3> dims{0, 0, 0};
  std::array<float, 3> spacing{1, 1, 1};
  std::array<std::array<double, 4>, 3> affine{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};

  int64_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
  int64_t index(int64_t x, int64_t y, int64_t z) const { return x + dims[0] * (y + dims[1] * z); }
};

// Float voxels, `channels` interleaved (1 = scalar, 3 = RGB in [0,1]).
// Scalar values keep their physical units (NIfTI scl_slope/inter applied).
struct Volume {
  VolumeGrid grid;
  int channels = 1;
  VoxelType stored_type = VoxelType::f32;  // what the file held
  std::vector<float> data;                 // voxel_count() * channels
};

// Integer labels (0 = background), same grid conventions.
struct LabelVolume {
  VolumeGrid grid;
  std::vector<int32_t> labels;
};

// Axis-aligned box in voxels: origin and size.
struct Box {
  std::array<int64_t, 3> origin{0, 0, 0};
  std::array<int64_t, 3> size{0, 0, 0};
  int64_t voxel_count() const { return size[0] * size[1] * size[2]; }
};

// A 2D image, RGB float in [0,1] (grey expanded to RGB), and an optional mask
// (from a mask image or the image's alpha): 1 = inside the example region.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;     // width * height * 3
  std::vector<uint8_t> mask;  // empty = whole image, else width * height
};

// ---- I/O (baker/src/io) ----
// Reads NIfTI (.nii/.nii.gz), NRRD (.nrrd/.nhdr), raw + JSON sidecar (.raw with .json beside or
// given), OpenVDB float grids (.vdb). Errors name the file and the field.
Result<Volume> read_volume(const std::string& path);
Result<LabelVolume> read_labels(const std::string& path);
Result<Image> read_image(const std::string& path, bool alpha_as_mask = false);
Result<std::vector<uint8_t>> read_mask_image(const std::string& path, int width, int height);

// Writes atomically (temporary file + rename). 3-channel volumes become RGB24 NIfTI (values in
// [0,1] scaled to 0..255), 1-channel become float32 NIfTI, labels int32 NIfTI.
Status write_nifti(const std::string& path, const Volume& volume);
Status write_nifti_labels(const std::string& path, const LabelVolume& labels);
Status write_vdb(const std::string& path, const Volume& volume);  // FloatGrid "density"

// Fails with a message naming both files when dims (or, beyond tolerance, spacing/affine) differ.
Status check_same_grid(const VolumeGrid& a, const std::string& a_name, const VolumeGrid& b, const std::string& b_name);

// Copies a box out of a volume (box must lie inside).
Volume crop(const Volume& volume, const Box& box);

// The volume on cubic voxels (trilinear): the voxels' mean edge, or smaller so that every side
// keeps at least min_side voxels. A volume whose spacings agree within 1% comes back unchanged.
Volume resample_isotropic(const Volume& volume, int64_t min_side);

// A smaller level (downsample.cpp): per-axis integer factors ceil(d / max_dim), so that no axis
// exceeds max_dim (1 where it fits; all 1 for max_dim <= 0).
std::array<int64_t, 3> downsample_factors(const VolumeGrid& grid, int64_t max_dim);
// Block means over factor blocks (an axis's last block may be partial), rounded for integer
// scans; spacing times the factor, voxel centres at the blocks' centres.
Volume downsample(const Volume& volume, const std::array<int64_t, 3>& factors);
// Each block's most frequent label (background included; ties: the smaller label).
LabelVolume downsample_labels(const LabelVolume& labels, const std::array<int64_t, 3>& factors);

}  // namespace limner
