// Raw voxels with a JSON sidecar: "X.raw" described by "X.raw.json" or, failing that, "X.json".
// Keys: dims [x,y,z] (required), type (required: uint8 int8 uint16 int16 uint32 int32 float32
// float64), byte_order ("little" default, or "big"), spacing [x,y,z] mm (default 1),
// origin [x,y,z] mm (default 0), header_bytes (bytes to skip, default 0).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/io_internal.h"

namespace limner::io {
namespace {

Result<std::string> find_sidecar(const std::string& raw_path) {
  std::error_code ec;
  const std::string beside = raw_path + ".json";
  if (std::filesystem::exists(beside, ec)) return beside;
  std::filesystem::path p(raw_path);
  const std::string replaced = p.replace_extension(".json").string();
  if (std::filesystem::exists(replaced, ec)) return replaced;
  return file_error(raw_path, "raw volume needs a JSON sidecar (" + file_name(beside) + " or " + file_name(replaced) +
                                  ") giving dims and type");
}

Result<VoxelType> parse_type(const std::string& sidecar, const std::string& name) {
  static const std::pair<const char*, VoxelType> kTypes[] = {
      {"uint8", VoxelType::u8},   {"int8", VoxelType::i8},   {"uint16", VoxelType::u16},  {"int16", VoxelType::i16},
      {"uint32", VoxelType::u32}, {"int32", VoxelType::i32}, {"float32", VoxelType::f32}, {"float64", VoxelType::f64}};
  for (const auto& [n, t] : kTypes)
    if (name == n) return t;
  return file_error(sidecar, "unsupported type '" + name +
                                 "' (expected uint8, int8, uint16, int16, uint32, int32, float32 or float64)");
}

void swap_bytes(std::vector<uint8_t>& bytes, size_t width) {
  if (width == 1) return;
  for (size_t i = 0; i + width <= bytes.size(); i += width) std::reverse(bytes.begin() + i, bytes.begin() + i + width);
}

}  // namespace

Result<RawVoxels> read_raw_sidecar(const std::string& path) {
  auto sidecar = find_sidecar(path);
  if (!sidecar) return std::move(sidecar).error();
  nlohmann::json j;
  {
    std::ifstream in(*sidecar);
    if (!in) return file_error(*sidecar, "cannot open");
    j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return file_error(*sidecar, "not a JSON object");
  }
  RawVoxels raw;
  auto triple = [&](const char* key, auto& out, bool required) -> Status {
    if (!j.contains(key)) {
      if (required) return file_error(*sidecar, std::string("missing key '") + key + "'");
      return {};
    }
    const auto& v = j[key];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      return file_error(*sidecar, std::string("'") + key + "' must be an array of 3 numbers");
    for (int i = 0; i < 3; ++i) out[i] = v[i].get<std::remove_reference_t<decltype(out[0])>>();
    return {};
  };
  if (Status s = triple("dims", raw.grid.dims, true); !s.ok()) return s.error();
  if (Status s = check_dims(*sidecar, raw.grid.dims); !s.ok()) return s.error();
  if (Status s = triple("spacing", raw.grid.spacing, false); !s.ok()) return s.error();
  for (float sp : raw.grid.spacing)
    if (!(sp > 0) || !std::isfinite(sp)) return file_error(*sidecar, "'spacing' must be positive");
  std::array<double, 3> origin{0, 0, 0};
  if (Status s = triple("origin", origin, false); !s.ok()) return s.error();
  if (!j.contains("type") || !j["type"].is_string()) return file_error(*sidecar, "missing key 'type' (a string)");
  auto type = parse_type(*sidecar, j["type"].get<std::string>());
  if (!type) return std::move(type).error();
  raw.type = *type;
  bool big_endian = false;
  if (j.contains("byte_order")) {
    const std::string order = j["byte_order"].is_string() ? j["byte_order"].get<std::string>() : "";
    if (order != "little" && order != "big") return file_error(*sidecar, "'byte_order' must be \"little\" or \"big\"");
    big_endian = order == "big";
  }
  uint64_t header_bytes = 0;
  if (j.contains("header_bytes")) {
    if (!j["header_bytes"].is_number_unsigned())
      return file_error(*sidecar, "'header_bytes' must be a non-negative integer");
    header_bytes = j["header_bytes"].get<uint64_t>();
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) raw.grid.affine[r][c] = r == c ? raw.grid.spacing[c] : 0.0;
    raw.grid.affine[r][3] = origin[r];
  }

  const uint64_t need = static_cast<uint64_t>(raw.grid.voxel_count()) * voxel_type_size(raw.type);
  std::error_code ec;
  const uint64_t have = std::filesystem::file_size(path, ec);
  if (ec) return file_error(path, "cannot read size");
  if (have < header_bytes + need)
    return truncated_error(path, have, header_bytes + need,
                           file_name(*sidecar) + ": " + std::to_string(header_bytes) + " header bytes + dims x " +
                               voxel_type_name(raw.type));
  if (have - header_bytes != need)
    return file_error(path, "holds " + std::to_string(have) + " bytes but " + file_name(*sidecar) + " describes " +
                                std::to_string(header_bytes) + " + " + std::to_string(need) + " (dims x " +
                                voxel_type_name(raw.type) + ")");
  std::ifstream in(path, std::ios::binary);
  raw.bytes.resize(need);
  in.seekg(static_cast<std::streamoff>(header_bytes));
  if (!in.read(reinterpret_cast<char*>(raw.bytes.data()), static_cast<std::streamsize>(need)))
    return file_error(path, "read failed");
  if (big_endian != (std::endian::native == std::endian::big)) swap_bytes(raw.bytes, voxel_type_size(raw.type));
  return raw;
}

}  // namespace limner::io
