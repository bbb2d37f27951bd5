// The constants of format/include/limner/pack_format.h that a reader needs (SPEC.md names each).
export const IDENTIFIER = new Uint8Array([0xab, 0x4c, 0x49, 0x4d, 0x4e, 0x45, 0x52, 0xbb, 0x0d, 0x0a, 0x1a, 0x0a]);
export const READER_MAJOR = 1;
export const READER_MINOR = 2;
export const READER_VERSION = `${READER_MAJOR}.${READER_MINOR}`;
export const SECTION_ALIGNMENT = 64n;
export const HEADER_SIZE = 128;
export const ENTRY_SIZE = 128;
export const MAX_HEADER_OR_ENTRY_SIZE = 4096;

export const MAX_OBJECTS = 255;
export const MAX_VOLUME_VOXELS = 2 ** 31;
export const MAX_TILING_CELLS = 2 ** 28;
export const MIN_COLOURS = 1;
export const MAX_COLOURS = 16;
export const MAX_ATLAS_SLOT_SIZE = 256;
export const MAX_ATLAS_SETS = MAX_OBJECTS;
export const MAX_ATLAS_GUTTER = 1;
export const MIN_OPACITY_ENTRIES = 2;
export const MAX_OPACITY_ENTRIES = 4096;
export const MAX_GRADIENT_BINS = 256;
export const MAX_OPACITY_TABLES = 1024;
export const MIN_BRICK_SIZE = 2;
export const MAX_BRICK_SIZE = 64;
export const VIEW_SCHEMA_VERSION = 1;
export const MAX_VIEW_NAME_BYTES = 63;
export const MAX_VIEWS = 1024;
export const MAX_VIEW_SECTION_BYTES = 4 * 1024 * 1024;
export const OBJECT_RECORD_SIZE = 160;

export const FEATURE_ZSTD = 1n << 0n;
export const FEATURE_ATLAS_GUTTER = 1n << 1n;
export const FEATURE_OBJECT_MASKS = 1n << 2n;
export const FEATURE_OBLIQUE_TILING = 1n << 3n;
export const KNOWN_FEATURES = FEATURE_ZSTD | FEATURE_ATLAS_GUTTER | FEATURE_OBJECT_MASKS | FEATURE_OBLIQUE_TILING;
// TILE params[4] = TILING_OBLIQUE: the lattice is turned by OBLIQUE_TILING / OBLIQUE_TILING_DENOMINATOR
// (rows) about the volume's centre (SPEC.md "Texture lookup").
export const TILING_OBLIQUE = 1;
export const OBLIQUE_TILING_DENOMINATOR = 79;
export const OBLIQUE_TILING = [[-21, 70, 30], [30, -21, 70], [70, 30, -21]] as const;

export const CODEC_NONE = 0;
export const CODEC_ZSTD = 1;

export const ELEM_BYTES = 0;
export const ELEM_U8 = 1;
export const ELEM_U16 = 2;
export const ELEM_U32 = 3;
export const ELEM_I16 = 4;
export const ELEM_I32 = 5;
export const ELEM_F32 = 6;
export const ELEM_STRUCT = 7;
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
