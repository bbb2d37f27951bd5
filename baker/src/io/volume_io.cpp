// Format dispatch, conversion of decoded voxels to float volumes / integer labels, grid checks.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "io/io_internal.h"

namespace limner {
namespace io {

size_t voxel_type_size(VoxelType t) {
  switch (t) {
    case VoxelType::u8:
    case VoxelType::i8:
    case VoxelType::rgb8: return 1;
    case VoxelType::u16:
    case VoxelType::i16: return 2;
    case VoxelType::u32:
    case VoxelType::i32:
    case VoxelType::f32: return 4;
    case VoxelType::f64: return 8;
  }
  return 1;
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

bool ends_with(const std::string& s, const std::string& suffix) {
  if (suffix.size() > s.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

Error file_error(const std::string& path, const std::string& what) {
  return make_error(Errc::bad_input, file_name(path) + ": " + what);
}

Status check_readable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return make_error(Errc::io_error, file_name(path) + ": no such file");
  if (std::filesystem::is_directory(path, ec)) return make_error(Errc::io_error, file_name(path) + ": is a directory");
  if (access(path.c_str(), R_OK) != 0) return make_error(Errc::io_error, file_name(path) + ": not readable");
  return {};
}

std::string temporary_path_for(const std::string& path) {
  static std::atomic<int> counter{0};
  const std::filesystem::path p(path);
  // Keep every extension (".nii.gz") so the library writing the temporary picks the same encoding.
  const std::string name = p.filename().string();
  const size_t dot = name.find('.');
  const std::string stem = dot == std::string::npos ? name : name.substr(0, dot);
  const std::string extensions = dot == std::string::npos ? "" : name.substr(dot);
  const std::string tmp_name =
      "." + stem + ".tmp" + std::to_string(getpid()) + "-" + std::to_string(counter.fetch_add(1)) + extensions;
  return (p.parent_path() / tmp_name).string();
}

Status commit_temporary(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    return make_error(Errc::io_error, file_name(path) + ": cannot rename temporary into place");
  }
  return {};
}

Status check_dims(const std::string& path, const std::array<int64_t, 3>& dims) {
  int64_t count = 1;
  for (int64_t d : dims) {
    if (d <= 0)
      return file_error(path, "dims must be positive (got " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) +
                                  "x" + std::to_string(dims[2]) + ")");
    if (count > std::numeric_limits<int64_t>::max() / 16 / d) return file_error(path, "dims too large");
    count *= d;
  }
  return {};
}

std::array<float, 3> spacing_from_affine(const std::array<std::array<double, 4>, 3>& affine) {
  std::array<float, 3> spacing{1, 1, 1};
  for (int c = 0; c < 3; ++c) {
    const double n = std::sqrt(affine[0][c] * affine[0][c] + affine[1][c] * affine[1][c] + affine[2][c] * affine[2][c]);
    if (n > 0 && std::isfinite(n)) spacing[c] = static_cast<float>(n);
  }
  return spacing;
}

namespace {

Result<RawVoxels> read_raw_any(const std::string& path) {
  if (Status s = check_readable(path); !s.ok()) return s.error();
  if (ends_with(path, ".nii") || ends_with(path, ".nii.gz") || ends_with(path, ".hdr") || ends_with(path, ".img"))
    return read_nifti(path);
  if (ends_with(path, ".nrrd") || ends_with(path, ".nhdr")) return read_nrrd(path);
  if (ends_with(path, ".raw")) return read_raw_sidecar(path);
  return file_error(path, "unknown volume format (expected .nii, .nii.gz, .nrrd, .nhdr, .raw or .vdb)");
}

template <class T>
void convert_to_float(const uint8_t* bytes, size_t count, double slope, double inter, float* out) {
  for (size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, bytes + i * sizeof(T), sizeof(T));
    out[i] = static_cast<float>(slope * static_cast<double>(v) + inter);
  }
}

template <class T>
bool convert_to_labels(const uint8_t* bytes, size_t count, double slope, double inter, int32_t* out) {
  for (size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, bytes + i * sizeof(T), sizeof(T));
    const double x = slope * static_cast<double>(v) + inter;
    if (!(x == std::floor(x)) || x < std::numeric_limits<int32_t>::min() || x > std::numeric_limits<int32_t>::max())
      return false;
    out[i] = static_cast<int32_t>(x);
  }
  return true;
}

}  // namespace
}  // namespace io

Result<Volume> read_volume(const std::string& path) {
  if (io::ends_with(path, ".vdb")) {
    if (Status s = io::check_readable(path); !s.ok()) return s.error();
    return io::read_vdb(path);
  }
  auto raw = io::read_raw_any(path);
  if (!raw) return std::move(raw).error();
  Volume volume;
  volume.grid = raw->grid;
  volume.stored_type = raw->type;
  volume.channels = raw->channels;
  const size_t count = static_cast<size_t>(raw->grid.voxel_count()) * static_cast<size_t>(raw->channels);
  volume.data.resize(count);
  const uint8_t* b = raw->bytes.data();
  float* out = volume.data.data();
  switch (raw->type) {
    case VoxelType::u8: io::convert_to_float<uint8_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::i8: io::convert_to_float<int8_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::u16: io::convert_to_float<uint16_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::i16: io::convert_to_float<int16_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::u32: io::convert_to_float<uint32_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::i32: io::convert_to_float<int32_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::f32: io::convert_to_float<float>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::f64: io::convert_to_float<double>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::rgb8: io::convert_to_float<uint8_t>(b, count, 1.0 / 255.0, 0.0, out); break;
  }
  return volume;
}

Result<LabelVolume> read_labels(const std::string& path) {
  if (io::ends_with(path, ".vdb")) return io::file_error(path, "labels cannot be read from OpenVDB float grids");
  auto raw = io::read_raw_any(path);
  if (!raw) return std::move(raw).error();
  if (raw->channels != 1)
    return io::file_error(path, "labels must be scalar, not " + std::string(voxel_type_name(raw->type)));
  LabelVolume labels;
  labels.grid = raw->grid;
  const size_t count = static_cast<size_t>(raw->grid.voxel_count());
  labels.labels.resize(count);
  const uint8_t* b = raw->bytes.data();
  int32_t* out = labels.labels.data();
  bool integral = true;
  switch (raw->type) {
    case VoxelType::u8: integral = io::convert_to_labels<uint8_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::i8: integral = io::convert_to_labels<int8_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::u16: integral = io::convert_to_labels<uint16_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::i16: integral = io::convert_to_labels<int16_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::u32: integral = io::convert_to_labels<uint32_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::i32: integral = io::convert_to_labels<int32_t>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::f32: integral = io::convert_to_labels<float>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::f64: integral = io::convert_to_labels<double>(b, count, raw->slope, raw->inter, out); break;
    case VoxelType::rgb8: integral = false; break;
  }
  if (!integral)
    return io::file_error(path, std::string("labels must be integers; ") + voxel_type_name(raw->type) +
                                    " voxels hold non-integral values");
  return labels;
}

Status check_same_grid(const VolumeGrid& a, const std::string& a_name, const VolumeGrid& b, const std::string& b_name) {
  auto dims_text = [](const VolumeGrid& g) {
    return std::to_string(g.dims[0]) + "x" + std::to_string(g.dims[1]) + "x" + std::to_string(g.dims[2]);
  };
  const std::string an = io::file_name(a_name), bn = io::file_name(b_name);
  if (a.dims != b.dims)
    return make_error(Errc::bad_input,
                      "grids differ: " + an + " is " + dims_text(a) + " voxels but " + bn + " is " + dims_text(b));
  for (int c = 0; c < 3; ++c) {
    const float tol = 1e-3f * std::max(std::abs(a.spacing[c]), std::abs(b.spacing[c])) + 1e-5f;
    if (std::abs(a.spacing[c] - b.spacing[c]) > tol)
      return make_error(Errc::bad_input, "grids differ: spacing along axis " + std::to_string(c) + " is " +
                                             std::to_string(a.spacing[c]) + " mm in " + an + " but " +
                                             std::to_string(b.spacing[c]) + " mm in " + bn);
  }
  // Affine: compare where the grid's corners land, within a tenth of the smallest voxel.
  float min_spacing = std::min({a.spacing[0], a.spacing[1], a.spacing[2]});
  const double tol = 0.1 * std::max(1e-3f, min_spacing);
  for (int corner = 0; corner < 8; ++corner) {
    const double idx[3] = {(corner & 1) ? double(a.dims[0] - 1) : 0.0, (corner & 2) ? double(a.dims[1] - 1) : 0.0,
                           (corner & 4) ? double(a.dims[2] - 1) : 0.0};
    for (int r = 0; r < 3; ++r) {
      const double pa = a.affine[r][0] * idx[0] + a.affine[r][1] * idx[1] + a.affine[r][2] * idx[2] + a.affine[r][3];
      const double pb = b.affine[r][0] * idx[0] + b.affine[r][1] * idx[1] + b.affine[r][2] * idx[2] + b.affine[r][3];
      if (std::abs(pa - pb) > tol)
        return make_error(Errc::bad_input, "grids differ: " + an + " and " + bn +
                                               " place their voxels differently in space (affines differ by " +
                                               std::to_string(std::abs(pa - pb)) + " mm)");
    }
  }
  return {};
}

Volume crop(const Volume& volume, const Box& box) {
  Volume out;
  out.channels = volume.channels;
  out.stored_type = volume.stored_type;
  out.grid = volume.grid;
  out.grid.dims = box.size;
  // Shift the affine origin to the box's first voxel.
  for (int r = 0; r < 3; ++r) {
    double shift = 0;
    for (int c = 0; c < 3; ++c) shift += volume.grid.affine[r][c] * static_cast<double>(box.origin[c]);
    out.grid.affine[r][3] = volume.grid.affine[r][3] + shift;
  }
  const int64_t ch = volume.channels;
  out.data.resize(static_cast<size_t>(box.voxel_count() * ch));
  const int64_t row = box.size[0] * ch;
  for (int64_t z = 0; z < box.size[2]; ++z)
    for (int64_t y = 0; y < box.size[1]; ++y) {
      const int64_t src = volume.grid.index(box.origin[0], box.origin[1] + y, box.origin[2] + z) * ch;
      const int64_t dst = (y + box.size[1] * z) * row;
      std::memcpy(out.data.data() + dst, volume.data.data() + src, static_cast<size_t>(row) * sizeof(float));
    }
  return out;
}

namespace {

// Source index and weight of the upper neighbour, per output voxel along one axis.
struct AxisTaps {
  std::vector<int64_t> lower;
  std::vector<float> weight;
};

AxisTaps axis_taps(int64_t n_out, int64_t n_in, double step) {
  AxisTaps t;
  t.lower.resize(size_t(n_out)), t.weight.resize(size_t(n_out));
  for (int64_t i = 0; i < n_out; ++i) {  // voxel centres: (i + 0.5) step = (x + 0.5) in input voxels
    const double x = std::clamp((double(i) + 0.5) * step - 0.5, 0.0, double(n_in - 1));
    const int64_t lo = std::min(int64_t(x), n_in - 1);
    t.lower[size_t(i)] = lo, t.weight[size_t(i)] = float(x - double(lo));
  }
  return t;
}

}  // namespace

Volume resample_isotropic(const Volume& volume, int64_t min_side) {
  const auto& s = volume.grid.spacing;
  const auto& d = volume.grid.dims;
  const float lo = std::min({s[0], s[1], s[2]}), hi = std::max({s[0], s[1], s[2]});
  if (!(lo > 0) || hi <= lo * 1.01f || volume.data.empty()) return volume;
  double edge = std::cbrt(double(s[0]) * double(s[1]) * double(s[2]));
  for (int a = 0; a < 3; ++a)
    edge = std::min(edge, double(d[a]) * double(s[a]) / double(std::max<int64_t>(min_side, 1)));
  Volume out;
  out.channels = volume.channels;
  out.stored_type = volume.stored_type;
  out.grid = volume.grid;
  AxisTaps taps[3];
  for (int a = 0; a < 3; ++a) {
    out.grid.dims[a] = std::max<int64_t>(1, std::llround(double(d[a]) * double(s[a]) / edge));
    out.grid.spacing[a] = float(edge);
    const double step = double(d[a]) / double(out.grid.dims[a]);
    for (int r = 0; r < 3; ++r) out.grid.affine[r][a] = volume.grid.affine[r][a] * step;
    taps[a] = axis_taps(out.grid.dims[a], d[a], step);
  }
  const int64_t ch = volume.channels;
  out.data.resize(size_t(out.grid.voxel_count() * ch));
  auto at = [&](int64_t x, int64_t y, int64_t z, int64_t c) {
    return volume.data[size_t(volume.grid.index(x, y, z) * ch + c)];
  };
  for (int64_t z = 0; z < out.grid.dims[2]; ++z)
    for (int64_t y = 0; y < out.grid.dims[1]; ++y)
      for (int64_t x = 0; x < out.grid.dims[0]; ++x) {
        const int64_t x0 = taps[0].lower[size_t(x)], y0 = taps[1].lower[size_t(y)], z0 = taps[2].lower[size_t(z)];
        const int64_t x1 = std::min(x0 + 1, d[0] - 1), y1 = std::min(y0 + 1, d[1] - 1), z1 = std::min(z0 + 1, d[2] - 1);
        const float fx = taps[0].weight[size_t(x)], fy = taps[1].weight[size_t(y)], fz = taps[2].weight[size_t(z)];
        for (int64_t c = 0; c < ch; ++c) {
          auto lerp = [](float a, float b, float f) { return a + (b - a) * f; };
          const float c00 = lerp(at(x0, y0, z0, c), at(x1, y0, z0, c), fx);
          const float c10 = lerp(at(x0, y1, z0, c), at(x1, y1, z0, c), fx);
          const float c01 = lerp(at(x0, y0, z1, c), at(x1, y0, z1, c), fx);
          const float c11 = lerp(at(x0, y1, z1, c), at(x1, y1, z1, c), fx);
          out.data[size_t(out.grid.index(x, y, z) * ch + c)] = lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
        }
      }
  return out;
}

}  // namespace limner
