// NRRD (.nrrd, .nhdr with detached data; raw/gzip; either byte order) through teem's nrrd.
// Teem byte-swaps and decompresses on load. Space directions are converted to RAS (the NIfTI
// convention) so affines from NRRD and NIfTI files compare directly.
#include <teem/nrrd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "io/io_internal.h"

namespace limner::io {
namespace {

struct NrrdNuke {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};

std::string take_biff_message() {
  char* text = biffGetDone(NRRD);
  std::string message = text ? text : "";
  std::free(text);
  // Teem's messages are multi-line "[nrrd] fn: ..." chains; keep the innermost cause, one line.
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  const size_t last_line = message.rfind('\n');
  if (last_line != std::string::npos) message = message.substr(last_line + 1);
  const size_t colon = message.find(": ");
  if (message.rfind("[nrrd]", 0) == 0 && colon != std::string::npos) message = message.substr(colon + 2);
  return message.empty() ? "unreadable NRRD" : message;
}

Result<VoxelType> voxel_type_of(const std::string& path, int type) {
  switch (type) {
    case nrrdTypeChar: return VoxelType::i8;
    case nrrdTypeUChar: return VoxelType::u8;
    case nrrdTypeShort: return VoxelType::i16;
    case nrrdTypeUShort: return VoxelType::u16;
    case nrrdTypeInt: return VoxelType::i32;
    case nrrdTypeUInt: return VoxelType::u32;
    case nrrdTypeFloat: return VoxelType::f32;
    case nrrdTypeDouble: return VoxelType::f64;
    default: break;
  }
  return file_error(path, std::string("unsupported type '") + airEnumStr(nrrdType, type) + "'");
}

// Where the data starts in an attached-data NRRD: after the first empty line.
Result<uint64_t> attached_data_offset(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  uint64_t offset = 0;
  while (std::getline(in, line)) {
    offset += line.size() + 1;
    if (line.empty() || line == "\r") return offset;
  }
  return file_error(path, "truncated: the NRRD header has no end (no empty line)");
}

// Teem reads a cut gzip stream without a word: check the data file(s) against the header first.
// Layouts this cannot judge (line skips, several data files, ascii/hex/bzip2) are left to teem.
Status check_nrrd_holds(const std::string& path) {
  std::unique_ptr<Nrrd, NrrdNuke> header(nrrdNew());
  std::unique_ptr<NrrdIoState, NrrdIoState* (*)(NrrdIoState*)> nio(nrrdIoStateNew(), &nrrdIoStateNix);
  nio->skipData = 1;
  if (nrrdLoad(header.get(), path.c_str(), nio.get()) != 0) return file_error(path, take_biff_message());
  const bool raw = nio->encoding == nrrdEncodingRaw, gzip = nio->encoding == nrrdEncodingGzip;
  const unsigned files = nio->dataFNArr ? nio->dataFNArr->len : 0;
  if ((!raw && !gzip) || files > 1 || nio->lineSkip != 0 || nio->dataFSkip) return {};
  const uint64_t expected = uint64_t(nrrdElementNumber(header.get())) * nrrdElementSize(header.get());
  std::string data_file = path;
  uint64_t offset = 0;
  if (files == 1) {
    const std::filesystem::path name(nio->dataFN[0]);
    data_file = (name.is_absolute() ? name : std::filesystem::path(path).parent_path() / name).string();
  } else {
    auto at = attached_data_offset(path);
    if (!at) return at.error();
    offset = *at;
  }
  if (gzip) return check_gzip_holds(data_file, offset, uint64_t(std::max(0L, nio->byteSkip)) + expected, "voxels");
  if (nio->byteSkip < 0) return check_file_holds(data_file, expected, "voxels at the end of the file");
  return check_file_holds(data_file, offset + uint64_t(nio->byteSkip) + expected, "header and voxels");
}

}  // namespace

Result<RawVoxels> read_nrrd(const std::string& path) {
  if (Status s = check_nrrd_holds(path); !s.ok()) return s.error();
  std::unique_ptr<Nrrd, NrrdNuke> nrrd(nrrdNew());
  if (nrrdLoad(nrrd.get(), path.c_str(), nullptr) != 0) return file_error(path, take_biff_message());
  auto type = voxel_type_of(path, nrrd->type);
  if (!type) return std::move(type).error();
  RawVoxels raw;
  raw.type = *type;
  unsigned first_spatial = 0;
  if (nrrd->dim == 4 && nrrd->axis[0].size == 3 && raw.type == VoxelType::u8) {
    raw.type = VoxelType::rgb8;  // interleaved RGB, 3 x X x Y x Z
    raw.channels = 3;
    first_spatial = 1;
  } else if (nrrd->dim == 4 && nrrd->axis[0].size == 1) {
    first_spatial = 1;
  } else if (nrrd->dim != 3 && nrrd->dim != 2) {
    return file_error(path, "only 3D scalar (or 3 x X x Y x Z uchar RGB) NRRD volumes are supported, not dimension " +
                                std::to_string(nrrd->dim));
  }
  const unsigned spatial = nrrd->dim - first_spatial;
  for (unsigned a = 0; a < 3; ++a)
    raw.grid.dims[a] = a < spatial ? static_cast<int64_t>(nrrd->axis[first_spatial + a].size) : 1;
  if (Status s = check_dims(path, raw.grid.dims); !s.ok()) return s.error();

  const bool lps = nrrd->space == nrrdSpaceLeftPosteriorSuperior || nrrd->space == nrrdSpaceScannerXYZ;
  const bool has_space = nrrd->spaceDim == 3;
  for (unsigned a = 0; a < 3; ++a) {
    const NrrdAxisInfo* axis = a < spatial ? &nrrd->axis[first_spatial + a] : nullptr;
    double spacing = 1.0;
    if (axis && std::isfinite(axis->spacing) && axis->spacing != 0) spacing = std::abs(axis->spacing);
    for (int r = 0; r < 3; ++r) {
      double v = (r == static_cast<int>(a)) ? spacing : 0.0;
      if (has_space && axis && std::isfinite(axis->spaceDirection[0])) v = axis->spaceDirection[r];
      if (lps && r < 2) v = -v;
      raw.grid.affine[r][a] = v;
    }
  }
  for (int r = 0; r < 3; ++r) {
    double origin = has_space && std::isfinite(nrrd->spaceOrigin[r]) ? nrrd->spaceOrigin[r] : 0.0;
    if (lps && r < 2) origin = -origin;
    raw.grid.affine[r][3] = origin;
  }
  raw.grid.spacing = has_space ? spacing_from_affine(raw.grid.affine)
                               : std::array<float, 3>{static_cast<float>(raw.grid.affine[0][0]),
                                                      static_cast<float>(raw.grid.affine[1][1]),
                                                      static_cast<float>(raw.grid.affine[2][2])};
  const size_t bytes = static_cast<size_t>(raw.grid.voxel_count()) * raw.channels * voxel_type_size(raw.type);
  if (nrrdElementNumber(nrrd.get()) * nrrdElementSize(nrrd.get()) < bytes)
    return file_error(path, "NRRD data shorter than its sizes");
  const auto* data = static_cast<const uint8_t*>(nrrd->data);
  raw.bytes.assign(data, data + bytes);
  return raw;
}

}  // namespace limner::io
