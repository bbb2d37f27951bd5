// NIfTI-1 (.nii, .nii.gz) through nifticlib: the only file that includes nifti1_io.h.
#include <nifti1_io.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>

#include "io/io_internal.h"

namespace limner {
namespace io {
namespace {

struct NiftiFree {
  void operator()(nifti_image* nim) const { nifti_image_free(nim); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiFree>;

Result<VoxelType> voxel_type_of(const std::string& path, int datatype) {
  switch (datatype) {
    case DT_UINT8: return VoxelType::u8;
    case DT_INT8: return VoxelType::i8;
    case DT_UINT16: return VoxelType::u16;
    case DT_INT16: return VoxelType::i16;
    case DT_UINT32: return VoxelType::u32;
    case DT_INT32: return VoxelType::i32;
    case DT_FLOAT32: return VoxelType::f32;
    case DT_FLOAT64: return VoxelType::f64;
    case DT_RGB24: return VoxelType::rgb8;
    default: break;
  }
  const char* name = nifti_datatype_string(datatype);
  return file_error(
      path, std::string("unsupported NIfTI datatype '") + (name ? name : "?") + "' (" + std::to_string(datatype) + ")");
}

void set_affine(nifti_image* nim, const VolumeGrid& grid) {
  mat44 m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = static_cast<float>(grid.affine[r][c]);
  m.m[3][3] = 1.0f;
  nim->sform_code = NIFTI_XFORM_SCANNER_ANAT;
  nim->sto_xyz = m;
  nim->sto_ijk = nifti_mat44_inverse(m);
  float qdx, qdy, qdz, qfac;
  nifti_mat44_to_quatern(m, &nim->quatern_b, &nim->quatern_c, &nim->quatern_d, &nim->qoffset_x, &nim->qoffset_y,
                         &nim->qoffset_z, &qdx, &qdy, &qdz, &qfac);
  nim->qfac = qfac;
  nim->qform_code = NIFTI_XFORM_SCANNER_ANAT;
  nim->qto_xyz = m;
  nim->qto_ijk = nim->sto_ijk;
}

// Writes `fill` into a fresh nifti_image of `datatype` on `grid`, via a temporary + rename.
template <class FillFn>
Status write_nifti_image(const std::string& path, const VolumeGrid& grid, int datatype, FillFn&& fill) {
  if (!(ends_with(path, ".nii") || ends_with(path, ".nii.gz")))
    return make_error(Errc::invalid_argument, file_name(path) + ": output must end in .nii or .nii.gz");
  if (Status s = check_dims(path, grid.dims); !s.ok()) return s;
  for (int64_t d : grid.dims)
    if (d > 32767) return make_error(Errc::invalid_argument, file_name(path) + ": NIfTI-1 dims are limited to 32767");
  // nifticlib reports failures only on stderr: check the directory first for a clean message.
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec) || access(parent.c_str(), W_OK) != 0)
    return make_error(Errc::io_error,
                      file_name(path) + ": cannot write (directory " + parent.string() + " missing or not writable)");
  nifti_set_debug_level(0);
  return write_atomically(path, [&](const std::string& temporary) -> Status {
    int dims[8] = {
        3, static_cast<int>(grid.dims[0]), static_cast<int>(grid.dims[1]), static_cast<int>(grid.dims[2]), 1, 1, 1, 1};
    NiftiPtr nim(nifti_make_new_nim(dims, datatype, 1));
    if (!nim || !nim->data) return make_error(Errc::out_of_memory, file_name(path) + ": cannot allocate NIfTI image");
    nim->dx = nim->pixdim[1] = grid.spacing[0];
    nim->dy = nim->pixdim[2] = grid.spacing[1];
    nim->dz = nim->pixdim[3] = grid.spacing[2];
    nim->xyz_units = NIFTI_UNITS_MM;
    nim->intent_code = NIFTI_INTENT_NONE;
    set_affine(nim.get(), grid);
    fill(nim->data);
    if (nifti_set_filenames(nim.get(), temporary.c_str(), 0, 1) != 0)
      return make_error(Errc::io_error, file_name(path) + ": cannot name NIfTI output");
    nifti_image_write(nim.get());
    std::error_code ec;
    const uintmax_t minimum = ends_with(path, ".gz") ? 1 : 352;  // gzip shrinks even the header
    if (!std::filesystem::exists(temporary, ec) || std::filesystem::file_size(temporary, ec) < minimum)
      return make_error(Errc::io_error, file_name(path) + ": cannot write (directory missing or not writable?)");
    return {};
  });
}

}  // namespace

Result<RawVoxels> read_nifti(const std::string& path) {
  nifti_set_debug_level(0);
  NiftiPtr nim(nifti_image_read(path.c_str(), 0));  // the header; voxels once they are known complete
  if (!nim) return file_error(path, "not a readable NIfTI file (bad header or truncated)");
  // nifticlib zero-fills what a cut file lacks and reads a cut gzip stream without a word.
  const std::string data_file = nim->iname ? nim->iname : path;
  const uint64_t end = uint64_t(nim->iname_offset) + uint64_t(nim->nvox) * uint64_t(nim->nbyper);
  if (Status s = ends_with(data_file, ".gz") ? check_gzip_holds(data_file, 0, end, "header and voxels")
                                             : check_file_holds(data_file, end, "header and voxels");
      !s.ok())
    return s.error();
  if (nifti_image_load(nim.get()) != 0 || !nim->data) return file_error(path, "NIfTI voxel data cannot be read");
  for (int d = 4; d <= 7; ++d)
    if (d <= nim->dim[0] && nim->dim[d] > 1)
      return file_error(
          path, "only 3D volumes are supported (dim[" + std::to_string(d) + "] = " + std::to_string(nim->dim[d]) + ")");
  auto type = voxel_type_of(path, nim->datatype);
  if (!type) return std::move(type).error();
  RawVoxels raw;
  raw.type = *type;
  raw.channels = raw.type == VoxelType::rgb8 ? 3 : 1;
  raw.grid.dims = {std::max(1, nim->nx), std::max(1, nim->ny), std::max(1, nim->nz)};
  if (Status s = check_dims(path, raw.grid.dims); !s.ok()) return s.error();
  const size_t bytes = static_cast<size_t>(raw.grid.voxel_count()) * raw.channels * voxel_type_size(raw.type);
  if (static_cast<size_t>(nim->nvox) * static_cast<size_t>(nim->nbyper) < bytes)
    return file_error(path, "NIfTI voxel data shorter than its dims");
  raw.bytes.assign(static_cast<const uint8_t*>(nim->data), static_cast<const uint8_t*>(nim->data) + bytes);
  if (raw.type != VoxelType::rgb8 && nim->scl_slope != 0.0f && std::isfinite(nim->scl_slope) &&
      std::isfinite(nim->scl_inter)) {
    raw.slope = nim->scl_slope;
    raw.inter = nim->scl_inter;
  }
  const float pix[3] = {nim->dx, nim->dy, nim->dz};
  for (int c = 0; c < 3; ++c) raw.grid.spacing[c] = (pix[c] > 0 && std::isfinite(pix[c])) ? std::abs(pix[c]) : 1.0f;
  const mat44* m = nim->sform_code > 0 ? &nim->sto_xyz : nim->qform_code > 0 ? &nim->qto_xyz : nullptr;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) raw.grid.affine[r][c] = m ? m->m[r][c] : (r == c ? raw.grid.spacing[c] : 0.0);
  return raw;
}

}  // namespace io

Status write_nifti(const std::string& path, const Volume& volume) {
  if (volume.channels != 1 && volume.channels != 3)
    return make_error(Errc::invalid_argument, io::file_name(path) + ": NIfTI output needs 1 or 3 channels, not " +
                                                  std::to_string(volume.channels));
  const size_t values = static_cast<size_t>(volume.grid.voxel_count()) * volume.channels;
  if (volume.data.size() != values)
    return make_error(Errc::invalid_argument, io::file_name(path) + ": volume data size does not match its dims");
  if (volume.channels == 3) {
    return io::write_nifti_image(path, volume.grid, DT_RGB24, [&](void* data) {
      auto* out = static_cast<uint8_t*>(data);
      for (size_t i = 0; i < values; ++i) {
        const float v = volume.data[i];
        out[i] = static_cast<uint8_t>(std::lround(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 255.0f));
      }
    });
  }
  return io::write_nifti_image(path, volume.grid, DT_FLOAT32,
                               [&](void* data) { std::memcpy(data, volume.data.data(), values * sizeof(float)); });
}

Status write_nifti_labels(const std::string& path, const LabelVolume& labels) {
  const size_t values = static_cast<size_t>(labels.grid.voxel_count());
  if (labels.labels.size() != values)
    return make_error(Errc::invalid_argument, io::file_name(path) + ": label data size does not match its dims");
  return io::write_nifti_image(path, labels.grid, DT_INT32,
                               [&](void* data) { std::memcpy(data, labels.labels.data(), values * sizeof(int32_t)); });
}

}  // namespace limner
