// On-disk layout of a Limner illustration pack, declared once, with every limit a reader or
// writer shares. See format/SPEC.md. All integers and floats are little-endian; every struct is
// plain, packed by natural alignment, and its size and field offsets are static_asserted below.
// Field comments give "@offset, size" in bytes.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace limner::pack {

// Readers use uncompressed payloads in place as arrays of their element type (zero copy) and
// memcpy headers into these structs, so the host must share the file's byte order. Every
// supported target (x86-64, AArch64, wasm) is little-endian; a big-endian port would need
// byte-swapping readers first.
static_assert(std::endian::native == std::endian::little, "Limner packs are little-endian; readers use them in place");

// ---- File identifier (like PNG / KTX2): non-ASCII byte, name, CR LF, Ctrl-Z, LF ----
inline constexpr uint8_t kIdentifier[12] = {0xAB, 'L', 'I', 'M', 'N', 'E', 'R', 0xBB, '\r', '\n', 0x1A, '\n'};

inline constexpr uint16_t kVersionMajor = 1;
inline constexpr uint16_t kVersionMinor = 2;
inline constexpr uint64_t kSectionAlignment = 64;
// The header and the entries may grow in a newer minor version, within reason: up to this size.
inline constexpr uint32_t kMaxHeaderOrEntrySize = 4096;

// ---- Limits shared by every reader and writer (SPEC.md names each where its section is) ----
// Objects per pack: the runtime's label texture (LABL, BNDY byte 0) holds OBJS index + 1 in 8 bits.
inline constexpr uint32_t kMaxObjects = 255;
// SVOL (and every per-voxel section): voxels per volume, so indices fit in 31 bits.
inline constexpr uint64_t kMaxVolumeVoxels = uint64_t(1) << 31;
// TILE cells per tiling (the baker's tiler refuses more).
inline constexpr uint64_t kMaxTilingCells = uint64_t(1) << 28;
// Wang colours per axis k (TILE params[2], ATLS params[2]): a set has k^4 cubes.
inline constexpr uint32_t kMinColours = 1, kMaxColours = 16;
// ATLS slot size S in texels (the atlas is 4S wide: 1024 at most, inside every GL 3D texture
// limit) and cube sets M (one per textured object).
inline constexpr uint32_t kMaxAtlasSlotSize = 256;
// The 3D texture edge every player this project targets provides (GL_MAX_3D_TEXTURE_SIZE of Mesa
// llvmpipe, of Chromium's SwiftShader and of desktop GPUs): the bake keeps atlases within it.
inline constexpr uint32_t kPortable3DTextureSize = 2048;
inline constexpr uint32_t kMaxAtlasSets = kMaxObjects;
// OTFN: entries per table N, gradient bins G, tables T.
inline constexpr uint32_t kMinOpacityEntries = 2, kMaxOpacityEntries = 4096;
inline constexpr uint32_t kMaxGradientBins = 256;
inline constexpr uint32_t kMaxOpacityTables = 1024;

// Required-feature bits. A reader refuses a pack that requires a bit it does not know.
enum Feature : uint64_t {
  kFeatureZstd = 1ull << 0,           // some section uses codec zstd
  kFeatureAtlasGutter = 1ull << 1,    // (1.1) ATLS slots hold each cube with a gutter of its tiling neighbours' texels
  kFeatureObjectMasks = 1ull << 2,    // (1.2) MASK holds one FloatGrid level set per object, not an Int32Grid
  kFeatureObliqueTiling = 1ull << 3,  // (1.2) the tiling's lattice is turned by kObliqueTiling (TILE params[4] = 1)
  kFeatureMetricLookup = 1ull << 4,   // (1.2) the texture lookup scales each axis by its spacing (TILE params[5] = 1)
  kFeatureVolumeOffset = 1ull << 5,   // (1.2) integer SVOL voxels hold value - offset (SVOL params[0] != 0)
  kFeatureDerivedGradients = 1ull << 6,  // (1.2) no GRAD: the player derives it from SVOL (SVOL params[1] = 1)
};
inline constexpr uint64_t kKnownFeatures = (kFeatureDerivedGradients << 1) - 1;  // bits 0..6, every one above
static_assert(kKnownFeatures == (kFeatureZstd | kFeatureAtlasGutter | kFeatureObjectMasks | kFeatureObliqueTiling |
                                 kFeatureMetricLookup | kFeatureVolumeOffset | kFeatureDerivedGradients));

constexpr uint32_t fourcc(char a, char b, char c, char d) {
  return uint32_t(uint8_t(a)) | uint32_t(uint8_t(b)) << 8 | uint32_t(uint8_t(c)) << 16 | uint32_t(uint8_t(d)) << 24;
}

// ---- Section kinds ----
enum SectionKind : uint32_t {
  kKindMeta = fourcc('M', 'E', 'T', 'A'),    // UTF-8 JSON: provenance, recipe, input hashes, timings
  kKindVolume = fourcc('S', 'V', 'O', 'L'),  // scalar volume: u8/u16/f32, dims x,y,z (x fastest), spacing
  kKindMask = fourcc('M', 'A', 'S', 'K'),    // object masks: OpenVDB grid stream (.vdb bytes), one level set per object
  kKindTiling = fourcc('T', 'I', 'L', 'E'),  // cube tiling: u8 or u16 cube index per cell, dims tx,ty,tz
  kKindAtlas = fourcc('A', 'T', 'L', 'S'),   // cube atlas: RGBA8, dims 4S x 4S x (M * L * S)
  kKindObjects = fourcc('O', 'B', 'J', 'S'),  // array of ObjectParams, dims[0] = count
  kKindOpacity =
      fourcc('O', 'T', 'F', 'N'),  // opacity transfer functions: f32, dims (entries, objects[, gradient bins])
  // 1.2, GPU-ready: what the runtime uploads as it is stored (SPEC.md "LABL", "GRAD", "BRCK").
  kKindLabels = fourcc('L', 'A', 'B', 'L'),  // u8 per voxel: OBJS index + 1, 0 = none (R8UI texture)
  kKindGradients =
      fourcc('G', 'R', 'A', 'D'),            // RGBA8 per voxel: unit gradient * 0.5 + 0.5, |gradient| (RGBA8 texture)
  kKindBricks = fourcc('B', 'R', 'C', 'K'),  // empty-space bricks: value range and objects present per brick
  // 1.2, optional: named views as UTF-8 JSON (SPEC.md "VIEW"; parsed by limner/view_section.h).
  kKindViews = fourcc('V', 'I', 'E', 'W'),
};
// VIEW limits (SPEC.md "VIEW").
inline constexpr uint32_t kViewSchemaVersion = 1;
inline constexpr size_t kMaxViewNameBytes = 63;
inline constexpr size_t kMaxViews = 1024;
inline constexpr uint64_t kMaxViewSectionBytes = 4u << 20;

enum Codec : uint8_t { kCodecNone = 0, kCodecZstd = 1 };

enum ElementType : uint8_t {
  kElemBytes = 0,  // opaque bytes (JSON, VDB stream)
  kElemU8 = 1,
  kElemU16 = 2,
  kElemU32 = 3,
  kElemI16 = 4,
  kElemI32 = 5,
  kElemF32 = 6,
  kElemStruct = 7,  // fixed-size records; size per record = raw_size / dims[0]
};

// Size in bytes of one element of a type (0 for bytes/struct).
constexpr uint32_t element_size(uint8_t t) {
  switch (t) {
    case kElemU8: return 1;
    case kElemU16:
    case kElemI16: return 2;
    case kElemU32:
    case kElemI32:
    case kElemF32: return 4;
    default: return 0;
  }
}

// ---- File header, at offset 0 ----
struct FileHeader {
  uint8_t identifier[12];      // @0, 12: kIdentifier
  uint16_t version_major;      // @12, 2
  uint16_t version_minor;      // @14, 2
  uint32_t header_size;        // @16, 4: sizeof(FileHeader) for this version
  uint32_t entry_size;         // @20, 4: sizeof(SectionEntry) for this version
  uint64_t file_size;          // @24, 8: total bytes; a shorter file is truncated
  uint64_t table_offset;       // @32, 8: section table, 64-byte aligned, after the last section
  uint32_t section_count;      // @40, 4
  uint32_t flags;              // @44, 4: reserved, 0
  uint64_t required_features;  // @48, 8: Feature bits a reader must know
  uint64_t optional_features;  // @56, 8: Feature bits a reader may ignore
  uint64_t table_checksum;     // @64, 8: xxHash64 (seed 0) of the section table bytes
  uint8_t reserved[48];        // @72, 48: 0
  uint64_t header_checksum;    // @120, 8: xxHash64 (seed 0) of bytes [0, 120) of this header
};
static_assert(sizeof(FileHeader) == 128);
static_assert(offsetof(FileHeader, identifier) == 0);
static_assert(offsetof(FileHeader, version_major) == 12);
static_assert(offsetof(FileHeader, version_minor) == 14);
static_assert(offsetof(FileHeader, header_size) == 16);
static_assert(offsetof(FileHeader, entry_size) == 20);
static_assert(offsetof(FileHeader, file_size) == 24);
static_assert(offsetof(FileHeader, table_offset) == 32);
static_assert(offsetof(FileHeader, section_count) == 40);
static_assert(offsetof(FileHeader, flags) == 44);
static_assert(offsetof(FileHeader, required_features) == 48);
static_assert(offsetof(FileHeader, optional_features) == 56);
static_assert(offsetof(FileHeader, table_checksum) == 64);
static_assert(offsetof(FileHeader, reserved) == 72);
static_assert(offsetof(FileHeader, header_checksum) == 120);

// ---- Section table entry ----
struct SectionEntry {
  uint32_t kind;         // @0, 4: SectionKind FourCC
  uint32_t id;           // @4, 4: distinguishes sections of one kind (0 for singletons)
  uint8_t codec;         // @8, 1: Codec
  uint8_t element_type;  // @9, 1: ElementType of the raw (decoded) payload
  uint8_t channels;      // @10, 1: components per element (RGBA8 atlas: 4)
  uint8_t rank;          // @11, 1: number of used dims (1..4)
  uint32_t flags;        // @12, 4: reserved, 0
  uint64_t offset;       // @16, 8: from file start, multiple of 64
  uint64_t stored_size;  // @24, 8: bytes in the file
  uint64_t raw_size;     // @32, 8: bytes after decoding (== stored_size for codec none)
  uint64_t checksum;     // @40, 8: xxHash64 (seed 0) of the stored bytes
  uint32_t dims[4];      // @48, 16: unused dims are 1
  float spacing[3];      // @64, 12: voxel size in mm (volume, mask, tiling cell = 1 voxel of the tiling grid)
  uint32_t reserved0;    // @76, 4: 0
  float value_range[2];  // @80, 8: min/max of the represented values (volume: data range)
  uint32_t params[6];    // @88, 24: kind-specific, see SPEC.md (atlas: slot size, sets, colours per axis, ...)
  uint64_t reserved[2];  // @112, 16: 0
};
static_assert(sizeof(SectionEntry) == 128);
static_assert(offsetof(SectionEntry, kind) == 0);
static_assert(offsetof(SectionEntry, id) == 4);
static_assert(offsetof(SectionEntry, codec) == 8);
static_assert(offsetof(SectionEntry, element_type) == 9);
static_assert(offsetof(SectionEntry, channels) == 10);
static_assert(offsetof(SectionEntry, rank) == 11);
static_assert(offsetof(SectionEntry, flags) == 12);
static_assert(offsetof(SectionEntry, offset) == 16);
static_assert(offsetof(SectionEntry, stored_size) == 24);
static_assert(offsetof(SectionEntry, raw_size) == 32);
static_assert(offsetof(SectionEntry, checksum) == 40);
static_assert(offsetof(SectionEntry, dims) == 48);
static_assert(offsetof(SectionEntry, spacing) == 64);
static_assert(offsetof(SectionEntry, reserved0) == 76);
static_assert(offsetof(SectionEntry, value_range) == 80);
static_assert(offsetof(SectionEntry, params) == 88);
static_assert(offsetof(SectionEntry, reserved) == 112);

// Kind-specific params[] indices.
// SVOL params[0]: the value offset, an int32 (two's complement): a u8 or u16 voxel s holds the
// value s + offset, so a CT's int16 Hounsfield units fit u16. 0 for f32.
// SVOL params[1]: where GRAD comes from: 0 the GRAD section, 1 derived by the player from SVOL.
enum VolumeParam { kVolumeValueOffset = 0, kVolumeGradients = 1 };
enum VolumeGradients : uint32_t { kGradientsStored = 0, kGradientsDerived = 1 };
inline constexpr int32_t volume_value_offset(const uint32_t (&params)[6]) {
  return int32_t(params[kVolumeValueOffset]);
}
inline constexpr bool volume_gradients_derived(const uint32_t (&params)[6]) {
  return params[kVolumeGradients] == kGradientsDerived;
}
enum AtlasParam { kAtlasSlotSize = 0, kAtlasSetCount = 1, kAtlasColours = 2, kAtlasLayersPerSet = 3, kAtlasGutter = 4 };
// Gutter texels on each side of a cube in its slot (ATLS params[4]): 0 (1.0 layout) or 1 (1.1).
inline constexpr uint32_t kMaxAtlasGutter = 1;
enum TilingParam { kTilingColours = 2, kTilingSeed = 3, kTilingOrientation = 4, kTilingSpace = 5 };
// TILE params[4]: how the lattice of tiling cells lies in the volume (SPEC.md "Texture lookup").
enum TilingOrientation : uint32_t {
  kTilingAxisAligned = 0,  // cell faces on planes of constant x, y or z (1.0 to 1.2 packs)
  kTilingOblique = 1,      // turned by kObliqueTiling about the volume's centre (feature bit 3)
};
// TILE params[5]: the units of the texture lookup's point (SPEC.md "Texture lookup").
enum TilingSpace : uint32_t {
  kTilingVoxelSpace = 0,   // volume voxels: on anisotropic voxels the texture is squashed (packs before 2026-12)
  kTilingMetricSpace = 1,  // each axis times its spacing over the voxels' mean edge (feature bit 4)
};
// The lookup's scale per axis: 1 in voxel space; in metric space spacing[a] / cbrt(sx * sy * sz),
// so that texels are cubes in millimetres and as many per voxel as in voxel space.
inline void lookup_axis_scale(uint32_t space, const float spacing[3], float out[3]) {
  const double mean_edge = std::cbrt(double(spacing[0]) * double(spacing[1]) * double(spacing[2]));
  for (int a = 0; a < 3; ++a)
    out[a] = space == kTilingMetricSpace && mean_edge > 0 ? float(double(spacing[a]) / mean_edge) : 1.0f;
}

// The oblique lattice's rotation, exactly: rows / 79 (the quaternion (2, -5, -5, -5) / sqrt 79). Its
// cell faces lie at least 26 degrees from every plane whose normal is an axis, a face diagonal or a
// body diagonal of the volume, so no slice a viewer picks by axis runs along a plane of cube faces,
// where every cube of one face colour would show the same shared face volume.
inline constexpr int kObliqueTilingDenominator = 79;
inline constexpr int kObliqueTiling[3][3] = {{-21, 70, 30}, {30, -21, 70}, {70, 30, -21}};
inline constexpr double oblique_tiling(int row, int col) {
  return double(kObliqueTiling[row][col]) / kObliqueTilingDenominator;
}

// ---- Per-object render parameters (OBJS section records) ----
enum ObjectFlags : uint32_t {
  kObjectVisible = 1u << 0,
  kObjectByValueRange = 1u << 1,  // unsegmented pack: object = scalar values in [value_min, value_max]
  kObjectHasCubes = 1u << 2,      // atlas_set is valid
};

struct ObjectParams {
  uint32_t label;              // @0, 4: mask label (0 = background, never an object)
  uint32_t flags;              // @4, 4: ObjectFlags
  char name[48];               // @8, 48: UTF-8, NUL-terminated and NUL-padded
  float value_min, value_max;  // @56, @60, 4 each: for kObjectByValueRange (in volume value units)
  float render_scale;          // @64, 4: voxels per cube edge when the tiling is applied (paper 5.2)
  float ambient;               // @68, 4: lighting parameter 1: ambient weight
  float diffuse;               // @72, 4: lighting parameter 2: diffuse weight
  float opacity;               // @76, 4: default opacity multiplier
  float silhouette_rgb[3];     // @80, 12: silhouette colour, linear 0..1
  float silhouette_strength;   // @92, 4: 0 = none
  uint32_t atlas_set;          // @96, 4: which cube set in the atlas
  uint32_t cube_size;          // @100, 4: C of this set (<= atlas slot size)
  uint32_t opacity_tf;         // @104, 4: index of the transfer function in the OTFN section
  uint32_t texture_source;     // @108, 4: 0 baked, 1 cubes_from another pack, 2 flat colour
  uint64_t input_hash;         // @112, 8: hash of the inputs + settings that produced the cubes (rebake reuse)
  uint8_t reserved[40];        // @120, 40: 0; pads the record to 160 bytes
};
static_assert(sizeof(ObjectParams) == 160);
static_assert(offsetof(ObjectParams, label) == 0);
static_assert(offsetof(ObjectParams, flags) == 4);
static_assert(offsetof(ObjectParams, name) == 8);
static_assert(offsetof(ObjectParams, value_min) == 56);
static_assert(offsetof(ObjectParams, value_max) == 60);
static_assert(offsetof(ObjectParams, render_scale) == 64);
static_assert(offsetof(ObjectParams, ambient) == 68);
static_assert(offsetof(ObjectParams, diffuse) == 72);
static_assert(offsetof(ObjectParams, opacity) == 76);
static_assert(offsetof(ObjectParams, silhouette_rgb) == 80);
static_assert(offsetof(ObjectParams, silhouette_strength) == 92);
static_assert(offsetof(ObjectParams, atlas_set) == 96);
static_assert(offsetof(ObjectParams, cube_size) == 100);
static_assert(offsetof(ObjectParams, opacity_tf) == 104);
static_assert(offsetof(ObjectParams, texture_source) == 108);
static_assert(offsetof(ObjectParams, input_hash) == 112);
static_assert(offsetof(ObjectParams, reserved) == 120);

// ---- Wang cube face colours (SPEC.md "Cube index table") ----
// A set with k colours per axis has k^4 cubes. Cube index i = in * k + j, where
// in = a + k*b + k*k*c encodes the colours of the -x (a), -y (b) and -z (c) faces,
// and j in [0, k) picks one of k cubes for that input. Its +x, +y, +z faces are
// (b + j) mod k, (c + j) mod k and (a + j) mod k. For k = 2 that is the 16-cube set:
// for every (-x,-y,-z) pair there are two cubes whose +faces differ on every axis,
// so a scanline tiler always has a choice, in every direction.
struct CubeFaces {
  uint8_t neg_x, pos_x, neg_y, pos_y, neg_z, pos_z;
};

constexpr uint32_t cube_count(uint32_t colours) { return colours * colours * colours * colours; }

constexpr CubeFaces cube_faces(uint32_t index, uint32_t colours = 2) {
  const uint32_t k = colours;
  const uint32_t j = index % k;
  const uint32_t in = index / k;
  const uint32_t a = in % k, b = (in / k) % k, c = in / (k * k);
  return CubeFaces{uint8_t(a),           uint8_t((b + j) % k), uint8_t(b),
                   uint8_t((c + j) % k), uint8_t(c),           uint8_t((a + j) % k)};
}

// The cube whose -x,-y,-z faces are (a,b,c), choice j.
constexpr uint32_t cube_index(uint32_t a, uint32_t b, uint32_t c, uint32_t j, uint32_t colours = 2) {
  return ((a + colours * b + colours * colours * c) * colours) + j;
}

// Atlas placement: set m, cube i of a set with L = ceil(cubes/16) layers, slot size S.
struct AtlasSlot {
  uint32_t x, y, z;  // texel origin of the cube's slot
};
constexpr AtlasSlot atlas_slot(uint32_t set, uint32_t cube, uint32_t slot_size, uint32_t layers_per_set) {
  return AtlasSlot{(cube % 4) * slot_size, ((cube / 4) % 4) * slot_size,
                   (set * layers_per_set + cube / 16) * slot_size};
}
constexpr uint32_t atlas_layers(uint32_t colours) { return (cube_count(colours) + 15) / 16; }

// ---- BNDY: object boundary field (SPEC.md "BNDY"), optional ----
// Per voxel two bytes, x fastest: the voxel's object (index into OBJS + 1, 0 = none, as MASK
// resolves it) and a quantised margin with a "mixed cell" flag. The renderer interpolates the
// signed margins of the 8 voxel centres around a point to draw smooth object outlines.
inline constexpr uint32_t kKindBoundary = fourcc('B', 'N', 'D', 'Y');
inline constexpr uint8_t kBoundaryMixed = 0x80;       // the cell from this voxel to +1 on each axis holds two objects
inline constexpr uint8_t kBoundaryMarginMask = 0x7F;  // margin, 1..127 (0 is invalid)
static_assert((kBoundaryMixed & kBoundaryMarginMask) == 0 && (kBoundaryMixed | kBoundaryMarginMask) == 0xFF);
enum BoundaryParam { kBoundarySigmaMilli = 0 };  // params[0]: the smoothing sigma in 1/1000 voxel (informational)

struct BoundaryTexel {
  uint8_t object;        // @0, 1: OBJS index + 1, 0 = none
  uint8_t margin_mixed;  // @1, 1: kBoundaryMixed | margin
};
static_assert(sizeof(BoundaryTexel) == 2);
static_assert(offsetof(BoundaryTexel, object) == 0);
static_assert(offsetof(BoundaryTexel, margin_mixed) == 1);

// ---- Stream order (SPEC.md section 6 "Streaming") ----
// The order in which the writer places sections after the table, so that a player reading the
// file front to back has what its first picture needs before MASK and META, which no player reads.
// The largest come first: a player decodes each section while the next ones arrive.
inline constexpr uint32_t kStreamOrder[] = {
    kKindVolume, kKindGradients, kKindBoundary, kKindLabels, kKindBricks, kKindTiling,
    kKindAtlas,  kKindObjects,   kKindOpacity,  kKindViews,  kKindMask,   kKindMeta,
};
// A kind's place in kStreamOrder; kinds this version does not know go just before MASK.
constexpr uint32_t stream_rank(uint32_t kind) {
  constexpr uint32_t unknown = 10;  // the index of kKindMask
  uint32_t i = 0;
  for (const uint32_t k : kStreamOrder) {
    if (k == kind) return i < unknown ? i : i + 1;
    ++i;
  }
  return unknown;
}
static_assert(stream_rank(kKindVolume) == 0 && stream_rank(kKindViews) < stream_rank(fourcc('X', 'X', 'X', 'X')) &&
              stream_rank(fourcc('X', 'X', 'X', 'X')) < stream_rank(kKindMask) &&
              stream_rank(kKindMask) < stream_rank(kKindMeta));

// ---- 1.2: GPU-ready sections ----
// LABL: u8, 1 channel, rank 3, dims = SVOL dims. GRAD: u8, 4 channels, rank 3, dims = SVOL dims;
// params[0] = the largest |gradient| before clamping, in 1/1000 (informational).
enum GradientParam { kGradientMaxMilli = 0 };

// BRCK: element type bytes, rank 3, dims = the brick grid (ceil(SVOL dims / B)), x fastest.
// Payload: count BrickRange records, then count + 1 u32 offsets, then offsets[count] u8 objects
// (OBJS index + 1, strictly ascending per brick). Brick b covers voxels [b*B - 1, (b+1)*B + 1)
// clamped to the volume: its own voxels and the one-voxel reach of trilinear filtering.
enum BrickParam { kBrickSize = 0, kBrickObjectEntries = 1 };
inline constexpr uint32_t kMinBrickSize = 2, kMaxBrickSize = 64, kDefaultBrickSize = 4;
struct BrickRange {
  uint16_t value_min;  // @0, 2: normalised value (v - SVOL min) / (max - min) * 65535, rounded, over the brick
  uint16_t value_max;  // @2, 2
};
static_assert(sizeof(BrickRange) == 4);
static_assert(offsetof(BrickRange, value_min) == 0);
static_assert(offsetof(BrickRange, value_max) == 2);
// Bytes of a BRCK payload for `count` bricks and `entries` object entries.
constexpr uint64_t brick_payload_size(uint64_t count, uint64_t entries) {
  return count * sizeof(BrickRange) + (count + 1) * sizeof(uint32_t) + entries;
}

}  // namespace limner::pack
