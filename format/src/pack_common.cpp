// Shared pieces of reading: FourCC names, hashing, section shape rules, the header checksum.
#include <xxhash.h>
#include <zstd.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

#include "pack_internal.h"

namespace limner {

std::string fourcc_string(uint32_t kind) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<unsigned char>((kind >> (8 * i)) & 0xFF);
    if (c >= 0x20 && c < 0x7F) {
      s.push_back(static_cast<char>(c));
    } else {
      static constexpr char kHex[] = "0123456789ABCDEF";
      s += "\\x";
      s.push_back(kHex[c >> 4]);
      s.push_back(kHex[c & 15]);
    }
  }
  return s;
}

uint64_t xxhash64(const void* data, size_t size, uint64_t seed) { return XXH64(data, size, seed); }

SectionData SectionData::view(std::span<const std::byte> bytes) {
  SectionData d;
  d.view_ = bytes;
  return d;
}

SectionData SectionData::allocate(size_t size, std::byte*& writable) {
  constexpr size_t kHugePage = size_t(2) << 20;
  const bool huge = size >= kHugePage;
  const std::align_val_t align{huge ? kHugePage : 64};
  const size_t rounded = huge ? (size / kHugePage + 1) * kHugePage : std::max<size_t>(size, 1);
  auto* p = static_cast<std::byte*>(::operator new(rounded, align));
#if defined(__linux__)
  if (huge) madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal costs nothing but speed
#endif
  SectionData d;
  d.owned_ = std::shared_ptr<const std::byte>(
      p, [align](const std::byte* b) { ::operator delete(const_cast<std::byte*>(b), align); });
  d.view_ = {p, size};
  writable = p;
  return d;
}

namespace detail {

std::string describe_section(const pack::SectionEntry& e, size_t index, uint64_t entry_offset) {
  return "section " + std::to_string(index) + " (" + fourcc_string(e.kind) + " id " + std::to_string(e.id) +
         ", table entry at byte " + std::to_string(entry_offset) + ", data at byte " + std::to_string(e.offset) + ")";
}

namespace {

bool is_known_kind(uint32_t kind) {
  switch (kind) {
    case pack::kKindMeta:
    case pack::kKindVolume:
    case pack::kKindMask:
    case pack::kKindTiling:
    case pack::kKindAtlas:
    case pack::kKindObjects:
    case pack::kKindOpacity: return true;
    case pack::kKindBoundary:
    case pack::kKindLabels:
    case pack::kKindGradients:
    case pack::kKindBricks: return true;
    default: return false;
  }
}

const char* element_name(uint8_t t) {
  static constexpr const char* kNames[] = {"bytes", "u8", "u16", "u32", "i16", "i32", "f32", "struct"};
  return t <= pack::kElemStruct ? kNames[t] : "unknown";
}

std::string dims_string(const pack::SectionEntry& e) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += (i ? " x " : "") + std::to_string(e.dims[i]);
  return s;
}

// Kind-specific rules of SPEC.md; the generic rules already hold.
std::optional<std::string> check_kind_shape(const pack::SectionEntry& e) {
  auto need = [&](bool ok, const std::string& why) -> std::optional<std::string> {
    return ok ? std::nullopt : std::optional<std::string>(why);
  };
  const uint8_t t = e.element_type;
  switch (e.kind) {
    case pack::kKindMeta: return need(t == pack::kElemBytes && e.channels == 1, "META must be bytes with 1 channel");
    case pack::kKindVolume: {
      if (auto r =
              need((t == pack::kElemU8 || t == pack::kElemU16 || t == pack::kElemF32) && e.channels == 1 && e.rank == 3,
                   std::string("SVOL must be u8, u16 or f32, 1 channel, rank 3 (is ") + element_name(t) + ", " +
                       std::to_string(e.channels) + " channels, rank " + std::to_string(e.rank) + ")"))
        return r;
      for (float s : e.spacing)
        if (!(std::isfinite(s) && s > 0)) return "SVOL spacing must be finite and positive";
      if (t == pack::kElemF32 && e.params[pack::kVolumeValueOffset] != 0)
        return "SVOL value offset (params[0]) must be 0 for f32, is " +
               std::to_string(pack::volume_value_offset(e.params));
      if (e.params[pack::kVolumeGradients] > pack::kGradientsDerived)
        return "SVOL gradients (params[1]) must be 0 (GRAD section) or 1 (derived), is " +
               std::to_string(e.params[pack::kVolumeGradients]);
      return need(
          std::isfinite(e.value_range[0]) && std::isfinite(e.value_range[1]) && e.value_range[0] <= e.value_range[1],
          "SVOL value_range must be finite with min <= max");
    }
    case pack::kKindMask:
      return need(t == pack::kElemBytes && e.channels == 1 && e.rank == 3,
                  "MASK must be bytes (an OpenVDB stream), 1 channel, rank 3 (dims = volume dims)");
    case pack::kKindTiling: {
      const uint32_t k = e.params[pack::kTilingColours];
      if (k < pack::kMinColours || k > pack::kMaxColours)
        return "TILE colours per axis (params[2]) must be 1..16, is " + std::to_string(k);
      if (const uint32_t o = e.params[pack::kTilingOrientation]; o > pack::kTilingOblique)
        return "TILE orientation (params[4]) must be 0 (axis-aligned) or 1 (oblique), is " + std::to_string(o);
      if (const uint32_t u = e.params[pack::kTilingSpace]; u > pack::kTilingMetricSpace)
        return "TILE lookup space (params[5]) must be 0 (voxels) or 1 (metric), is " + std::to_string(u);
      const uint8_t want = pack::cube_count(k) <= 256 ? pack::kElemU8 : pack::kElemU16;
      return need(t == want && e.channels == 1 && e.rank == 3,
                  std::string("TILE with ") + std::to_string(pack::cube_count(k)) + " cubes must be " +
                      element_name(want) + ", 1 channel, rank 3 (is " + element_name(t) + ")");
    }
    case pack::kKindAtlas: {
      if (auto r =
              need(t == pack::kElemU8 && e.channels == 4 && e.rank == 3, "ATLS must be u8 RGBA (4 channels), rank 3"))
        return r;
      const uint32_t slot = e.params[pack::kAtlasSlotSize], sets = e.params[pack::kAtlasSetCount];
      const uint32_t k = e.params[pack::kAtlasColours], layers = e.params[pack::kAtlasLayersPerSet];
      const uint32_t gutter = e.params[pack::kAtlasGutter];
      if (gutter > pack::kMaxAtlasGutter) return "ATLS gutter (params[4]) must be 0 or 1, is " + std::to_string(gutter);
      if (slot < 1 + 2 * gutter)
        return "ATLS slot size " + std::to_string(slot) + " cannot hold a cube with a gutter of " +
               std::to_string(gutter);
      if (slot < 1 || sets < 1 || k < pack::kMinColours || k > pack::kMaxColours)
        return "ATLS params need slot size >= 1, sets >= 1, colours 1..16 (are " + std::to_string(slot) + ", " +
               std::to_string(sets) + ", " + std::to_string(k) + ")";
      if (layers != pack::atlas_layers(k))
        return "ATLS layers per set (params[3]) must be ceil(k^4/16) = " + std::to_string(pack::atlas_layers(k)) +
               ", is " + std::to_string(layers);
      uint64_t depth = 0;
      if (__builtin_mul_overflow(uint64_t(sets) * layers, uint64_t(slot), &depth) || depth != e.dims[2] ||
          uint64_t(4) * slot != e.dims[0] || uint64_t(4) * slot != e.dims[1])
        return "ATLS dims " + dims_string(e) + " do not match 4S x 4S x (M*L*S) for S=" + std::to_string(slot) +
               ", M=" + std::to_string(sets) + ", L=" + std::to_string(layers);
      return std::nullopt;
    }
    case pack::kKindObjects:
      if (auto r =
              need(t == pack::kElemStruct && e.rank == 1 && e.channels == 1, "OBJS must be struct records, rank 1"))
        return r;
      return need(e.dims[0] == 0 || e.raw_size / e.dims[0] >= sizeof(pack::ObjectParams),
                  "OBJS records must be at least " + std::to_string(sizeof(pack::ObjectParams)) + " bytes");
    case pack::kKindOpacity:
      return need(t == pack::kElemF32 && e.channels == 1 && (e.rank == 2 || e.rank == 3),
                  "OTFN must be f32, 1 channel, rank 2 (entries, tables) or 3 (entries, gradient bins, tables)");
    case pack::kKindBoundary: return check_boundary_shape(e);
    case pack::kKindLabels:
    case pack::kKindGradients:
    case pack::kKindBricks: return check_gpu_shape(e);
    default: return std::nullopt;
  }
}

}  // namespace

std::optional<std::string> check_entry_shape(const pack::SectionEntry& e) {
  if (e.codec != pack::kCodecNone && e.codec != pack::kCodecZstd) return "unknown codec " + std::to_string(e.codec);
  if (e.codec == pack::kCodecNone && e.raw_size != e.stored_size)
    return "codec none but raw_size " + std::to_string(e.raw_size) + " != stored_size " + std::to_string(e.stored_size);
  if (e.rank < 1 || e.rank > 4) return "rank " + std::to_string(e.rank) + " is not 1..4";
  for (int i = e.rank; i < 4; ++i)
    if (e.dims[i] != 1) return "unused dim " + std::to_string(i) + " is " + std::to_string(e.dims[i]) + ", not 1";
  if (e.channels < 1) return std::string("channels is 0");
  if (e.element_type > pack::kElemStruct) {
    if (is_known_kind(e.kind)) return "unknown element type " + std::to_string(e.element_type);
    return std::nullopt;  // a newer minor's kind with a newer type: listed, not interpreted
  }
  const uint32_t es = pack::element_size(e.element_type);
  if (es != 0) {
    uint64_t n = uint64_t(es) * e.channels;
    for (int i = 0; i < e.rank; ++i)
      if (__builtin_mul_overflow(n, uint64_t(e.dims[i]), &n)) return "dims " + dims_string(e) + " overflow";
    if (n != e.raw_size)
      return "dims " + dims_string(e) + " x " + std::to_string(e.channels) + " channels x " +
             element_name(e.element_type) + " = " + std::to_string(n) + " bytes, but raw_size is " +
             std::to_string(e.raw_size);
  } else if (e.element_type == pack::kElemStruct) {
    if (e.dims[0] == 0 ? e.raw_size != 0 : e.raw_size % e.dims[0] != 0)
      return "struct section raw_size " + std::to_string(e.raw_size) + " is not a multiple of the record count " +
             std::to_string(e.dims[0]);
  }
  return check_kind_shape(e);
}

uint64_t header_checksum(std::span<const std::byte> header_bytes) {
  constexpr size_t kCovered = offsetof(pack::FileHeader, header_checksum);
  if (header_bytes.size() <= sizeof(pack::FileHeader)) return XXH64(header_bytes.data(), kCovered, 0);
  std::vector<std::byte> joined(header_bytes.begin(), header_bytes.begin() + kCovered);
  joined.insert(joined.end(), header_bytes.begin() + sizeof(pack::FileHeader), header_bytes.end());
  return XXH64(joined.data(), joined.size(), 0);
}

}  // namespace detail
}  // namespace limner
