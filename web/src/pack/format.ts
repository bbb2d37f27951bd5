// The names a reader uses for the numbers of format/include/limner/pack_format.h (SPEC.md names
// each). The numbers come from contract.ts, generated from that header: none is kept here.
import * as C from './contract';

export const IDENTIFIER = new Uint8Array(C.kIdentifier);
export const READER_MAJOR = C.kVersionMajor;
export const READER_MINOR = C.kVersionMinor;
export const READER_VERSION = `${READER_MAJOR}.${READER_MINOR}`;
export const SECTION_ALIGNMENT = BigInt(C.kSectionAlignment);
export const HEADER_SIZE = C.FileHeader.size;
export const ENTRY_SIZE = C.SectionEntry.size;
export const MAX_HEADER_OR_ENTRY_SIZE = C.kMaxHeaderOrEntrySize;

export const MAX_OBJECTS = C.kMaxObjects;
export const MAX_VOLUME_VOXELS = C.kMaxVolumeVoxels;
export const MAX_TILING_CELLS = C.kMaxTilingCells;
export const MIN_COLOURS = C.kMinColours;
export const MAX_COLOURS = C.kMaxColours;
export const MAX_ATLAS_SLOT_SIZE = C.kMaxAtlasSlotSize;
export const MAX_ATLAS_SETS = C.kMaxAtlasSets;
export const MAX_ATLAS_GUTTER = C.kMaxAtlasGutter;
export const MIN_OPACITY_ENTRIES = C.kMinOpacityEntries;
export const MAX_OPACITY_ENTRIES = C.kMaxOpacityEntries;
export const MAX_GRADIENT_BINS = C.kMaxGradientBins;
export const MAX_OPACITY_TABLES = C.kMaxOpacityTables;
export const MIN_BRICK_SIZE = C.kMinBrickSize;
export const MAX_BRICK_SIZE = C.kMaxBrickSize;
export const VIEW_SCHEMA_VERSION = C.kViewSchemaVersion;
export const MAX_VIEW_NAME_BYTES = C.kMaxViewNameBytes;
export const MAX_VIEWS = C.kMaxViews;
export const MAX_VIEW_SECTION_BYTES = C.kMaxViewSectionBytes;
export const OBJECT_RECORD_SIZE = C.ObjectParams.size;

export const FEATURE_ZSTD = BigInt(C.kFeatureZstd);
export const FEATURE_ATLAS_GUTTER = BigInt(C.kFeatureAtlasGutter);
export const FEATURE_OBJECT_MASKS = BigInt(C.kFeatureObjectMasks);
export const FEATURE_OBLIQUE_TILING = BigInt(C.kFeatureObliqueTiling);
export const FEATURE_METRIC_LOOKUP = BigInt(C.kFeatureMetricLookup);
export const FEATURE_VOLUME_OFFSET = BigInt(C.kFeatureVolumeOffset);
export const FEATURE_DERIVED_GRADIENTS = BigInt(C.kFeatureDerivedGradients);
// SVOL params[0] as an int32: a u8/u16 voxel s holds the value s + offset (0 for f32).
export const volumeValueOffset = (params: readonly number[]): number => params[C.kVolumeValueOffset]! | 0;
// SVOL params[1] = 1: the pack has no GRAD; the player derives it from SVOL.
export const volumeGradientsDerived = (params: readonly number[]): boolean => params[C.kVolumeGradients] === C.kGradientsDerived;
export const KNOWN_FEATURES = BigInt(C.kKnownFeatures);
// TILE params[4] = TILING_OBLIQUE: the lattice is turned by OBLIQUE_TILING / OBLIQUE_TILING_DENOMINATOR
// (rows) about the volume's centre (SPEC.md "Texture lookup").
export const TILING_OBLIQUE = C.kTilingOblique;
export const OBLIQUE_TILING_DENOMINATOR = C.kObliqueTilingDenominator;
export const OBLIQUE_TILING = C.kObliqueTiling;
// TILE params[5] = TILING_METRIC_SPACE: the lookup scales each axis by its spacing (lookupAxisScale).
export const TILING_METRIC_SPACE = C.kTilingMetricSpace;

// SPEC.md "Texture lookup": the lookup's scale per axis, spacing over the voxels' mean edge in
// metric space (texels are cubes in millimetres), else 1.
export function lookupAxisScale(metric: boolean, spacing: readonly number[]): [number, number, number] {
  const meanEdge = Math.cbrt(spacing[0]! * spacing[1]! * spacing[2]!);
  if (!metric || !(meanEdge > 0)) return [1, 1, 1];
  return [spacing[0]! / meanEdge, spacing[1]! / meanEdge, spacing[2]! / meanEdge];
}

export const CODEC_NONE = C.kCodecNone;
export const CODEC_ZSTD = C.kCodecZstd;

export const ELEM_BYTES = C.kElemBytes;
export const ELEM_U8 = C.kElemU8;
export const ELEM_U16 = C.kElemU16;
export const ELEM_U32 = C.kElemU32;
export const ELEM_I16 = C.kElemI16;
export const ELEM_I32 = C.kElemI32;
export const ELEM_F32 = C.kElemF32;
export const ELEM_STRUCT = C.kElemStruct;
export const ELEMENT_NAMES = ['bytes', 'u8', 'u16', 'u32', 'i16', 'i32', 'f32', 'struct'];

export function elementName(t: number): string {
  return t <= ELEM_STRUCT ? ELEMENT_NAMES[t]! : 'unknown';
}
export function elementSize(t: number): number {
  switch (t) {
    case ELEM_U8: return 1;
    case ELEM_U16: case ELEM_I16: return 2;
    case ELEM_U32: case ELEM_I32: case ELEM_F32: return 4;
    default: return 0;
  }
}

export const KNOWN_KINDS = ['META', 'SVOL', 'MASK', 'TILE', 'ATLS', 'OBJS', 'OTFN', 'BNDY', 'LABL', 'GRAD', 'BRCK'];

export function cubeCount(k: number): number {
  return k * k * k * k;
}
export function atlasLayers(k: number): number {
  return Math.floor((cubeCount(k) + 15) / 16);
}

export interface CubeFaces { negX: number; posX: number; negY: number; posY: number; negZ: number; posZ: number; }
/** cube_faces(i, k) of pack_format.h (SPEC.md "Cube index table"). */
export function cubeFaces(index: number, k: number): CubeFaces {
  const j = index % k;
  const n = Math.floor(index / k);
  const a = n % k, b = Math.floor(n / k) % k, c = Math.floor(n / (k * k));
  return { negX: a, posX: (b + j) % k, negY: b, posY: (c + j) % k, negZ: c, posZ: (a + j) % k };
}

export function brickGridDims(dims: readonly number[], brick: number): [number, number, number] {
  if (brick === 0) return [0, 0, 0];
  return [Math.ceil(dims[0]! / brick), Math.ceil(dims[1]! / brick), Math.ceil(dims[2]! / brick)];
}
