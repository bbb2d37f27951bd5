// A section table entry as read from the file, and the shape rules open() checks on it
// (SPEC.md section 4 and the kind-specific shape rules of section 7; format/src/pack_common.cpp).
import {
  atlasLayers, CODEC_NONE, CODEC_ZSTD, cubeCount, ELEM_BYTES, ELEM_F32, ELEM_STRUCT, ELEM_U16, ELEM_U8, elementName,
  elementSize, KNOWN_KINDS, MAX_ATLAS_GUTTER, MAX_BRICK_SIZE, MAX_COLOURS, MIN_BRICK_SIZE, MIN_COLOURS, OBJECT_RECORD_SIZE, TILING_METRIC_SPACE, TILING_OBLIQUE,
} from './format';
import { SectionEntry } from './contract';
import { fourccString, stdFloat as stdF } from './util';

/** An entry with its u64 fields as BigInt, before they are known to be small. */
export interface RawEntry {
  kindCode: number; kind: string; id: number; codec: number; elementType: number; channels: number; rank: number;
  flags: number; offset: bigint; storedSize: bigint; rawSize: bigint; checksum: bigint;
  dims: [number, number, number, number]; spacing: [number, number, number]; valueRange: [number, number];
  params: number[];
}

export function readRawEntry(dv: DataView, at: number): RawEntry {
  const E = SectionEntry;  // byte offsets, generated from pack_format.h
  const u32 = (o: number) => dv.getUint32(at + o, true), f32 = (o: number) => dv.getFloat32(at + o, true);
  const kindCode = u32(E.kind);
  return {
    kindCode,
    kind: fourccString(kindCode),
    id: u32(E.id),
    codec: dv.getUint8(at + E.codec),
    elementType: dv.getUint8(at + E.element_type),
    channels: dv.getUint8(at + E.channels),
    rank: dv.getUint8(at + E.rank),
    flags: u32(E.flags),
    offset: dv.getBigUint64(at + E.offset, true),
    storedSize: dv.getBigUint64(at + E.stored_size, true),
    rawSize: dv.getBigUint64(at + E.raw_size, true),
    checksum: dv.getBigUint64(at + E.checksum, true),
    dims: [0, 1, 2, 3].map((i) => u32(E.dims + 4 * i)) as [number, number, number, number],
    spacing: [0, 1, 2].map((i) => f32(E.spacing + 4 * i)) as [number, number, number],
    valueRange: [f32(E.value_range), f32(E.value_range + 4)],
    params: [0, 1, 2, 3, 4, 5].map((i) => u32(E.params + 4 * i)),
  };
}

function dimsString(e: RawEntry): string {
  return e.dims.join(' x ');
}

const U64_LIMIT = 1n << 64n;

function need(ok: boolean, why: string): string | null {
  return ok ? null : why;
}

function boundaryShape(e: RawEntry): string | null {
  if (e.elementType !== ELEM_U8 || e.channels !== 2 || e.rank !== 3)
    return 'BNDY must be u8 with 2 channels (object, margin), rank 3 (dims = volume dims)';
  const top = e.valueRange[1];
  if (e.valueRange[0] !== 0 || !(top >= 0 && top <= 255 && top === Math.floor(top)))
    return `BNDY value_range must be (0, the largest object value 0..255), is (${stdF(e.valueRange[0])}, ${stdF(top)})`;
  return null;
}

function gpuShape(e: RawEntry): string | null {
  const name = e.kind;
  if (e.kind === 'LABL' || e.kind === 'GRAD') {
    const channels = e.kind === 'LABL' ? 1 : 4;
    if (e.elementType !== ELEM_U8 || e.channels !== channels || e.rank !== 3)
      return `${name} must be u8 with ${channels} channel(s), rank 3 (dims = volume dims)`;
    return null;
  }
  // BRCK
  const brick = e.params[0]!;
  if (e.elementType !== ELEM_BYTES || e.channels !== 1 || e.rank !== 3)
    return 'BRCK must be bytes, 1 channel, rank 3 (dims = the brick grid)';
  if (brick < MIN_BRICK_SIZE || brick > MAX_BRICK_SIZE)
    return `BRCK brick size (params[0]) must be ${MIN_BRICK_SIZE}..${MAX_BRICK_SIZE}, is ${brick}`;
  const maxDim = 1 << 20;
  if (e.dims[0] > maxDim || e.dims[1] > maxDim || e.dims[2] > maxDim) return 'BRCK dims too large';
  const count = BigInt(e.dims[0]) * BigInt(e.dims[1]) * BigInt(e.dims[2]);
  if (e.rawSize !== brickPayloadSize(count, BigInt(e.params[1]!)))
    return `BRCK raw_size ${e.rawSize} is not 8 x bricks + 4 + entries (params[1])`;
  return null;
}

export function brickPayloadSize(count: bigint, entries: bigint): bigint {
  return count * 4n + (count + 1n) * 4n + entries;
}

function kindShape(e: RawEntry): string | null {
  const t = e.elementType;
  switch (e.kind) {
    case 'META':
      return need(t === ELEM_BYTES && e.channels === 1, 'META must be bytes with 1 channel');
    case 'SVOL': {
      const r = need((t === ELEM_U8 || t === ELEM_U16 || t === ELEM_F32) && e.channels === 1 && e.rank === 3,
        `SVOL must be u8, u16 or f32, 1 channel, rank 3 (is ${elementName(t)}, ${e.channels} channels, rank ${e.rank})`);
      if (r) return r;
      for (const s of e.spacing) if (!(Number.isFinite(s) && s > 0)) return 'SVOL spacing must be finite and positive';
      if (t === ELEM_F32 && e.params[0] !== 0) return `SVOL value offset (params[0]) must be 0 for f32, is ${e.params[0]! | 0}`;
      if (e.params[1]! > 1) return `SVOL gradients (params[1]) must be 0 (GRAD section) or 1 (derived), is ${e.params[1]}`;
      return need(Number.isFinite(e.valueRange[0]) && Number.isFinite(e.valueRange[1]) && e.valueRange[0] <= e.valueRange[1],
        'SVOL value_range must be finite with min <= max');
    }
    case 'MASK':
      return need(t === ELEM_BYTES && e.channels === 1 && e.rank === 3,
        'MASK must be bytes (an OpenVDB stream), 1 channel, rank 3 (dims = volume dims)');
    case 'TILE': {
      const k = e.params[2]!;
      if (k < MIN_COLOURS || k > MAX_COLOURS) return `TILE colours per axis (params[2]) must be 1..16, is ${k}`;
      const o = e.params[4]!;
      if (o > TILING_OBLIQUE) return `TILE orientation (params[4]) must be 0 (axis-aligned) or 1 (oblique), is ${o}`;
      const u = e.params[5]!;
      if (u > TILING_METRIC_SPACE) return `TILE lookup space (params[5]) must be 0 (voxels) or 1 (metric), is ${u}`;
      const want = cubeCount(k) <= 256 ? ELEM_U8 : ELEM_U16;
      return need(t === want && e.channels === 1 && e.rank === 3,
        `TILE with ${cubeCount(k)} cubes must be ${elementName(want)}, 1 channel, rank 3 (is ${elementName(t)})`);
    }
    case 'ATLS': {
      const r = need(t === ELEM_U8 && e.channels === 4 && e.rank === 3, 'ATLS must be u8 RGBA (4 channels), rank 3');
      if (r) return r;
      const [slot, sets, k, layers, gutter] = e.params as [number, number, number, number, number];
      if (gutter > MAX_ATLAS_GUTTER) return `ATLS gutter (params[4]) must be 0 or 1, is ${gutter}`;
      if (slot < 1 + 2 * gutter) return `ATLS slot size ${slot} cannot hold a cube with a gutter of ${gutter}`;
      if (slot < 1 || sets < 1 || k < MIN_COLOURS || k > MAX_COLOURS)
        return `ATLS params need slot size >= 1, sets >= 1, colours 1..16 (are ${slot}, ${sets}, ${k})`;
      if (layers !== atlasLayers(k))
        return `ATLS layers per set (params[3]) must be ceil(k^4/16) = ${atlasLayers(k)}, is ${layers}`;
      const depth = BigInt(sets) * BigInt(layers) * BigInt(slot);
      if (depth >= U64_LIMIT || depth !== BigInt(e.dims[2]) || 4 * slot !== e.dims[0] || 4 * slot !== e.dims[1])
        return `ATLS dims ${dimsString(e)} do not match 4S x 4S x (M*L*S) for S=${slot}, M=${sets}, L=${layers}`;
      return null;
    }
    case 'OBJS': {
      const r = need(t === ELEM_STRUCT && e.rank === 1 && e.channels === 1, 'OBJS must be struct records, rank 1');
      if (r) return r;
      return need(e.dims[0] === 0 || e.rawSize / BigInt(e.dims[0]) >= BigInt(OBJECT_RECORD_SIZE),
        `OBJS records must be at least ${OBJECT_RECORD_SIZE} bytes`);
    }
    case 'OTFN':
      return need(t === ELEM_F32 && e.channels === 1 && (e.rank === 2 || e.rank === 3),
        'OTFN must be f32, 1 channel, rank 2 (entries, tables) or 3 (entries, gradient bins, tables)');
    case 'BNDY': return boundaryShape(e);
    case 'LABL': case 'GRAD': case 'BRCK': return gpuShape(e);
    default: return null;
  }
}

/** check_entry_shape(): codec, element type, rank, dims, channels, sizes, kind shape. A reason or null. */
export function checkEntryShape(e: RawEntry): string | null {
  if (e.codec !== CODEC_NONE && e.codec !== CODEC_ZSTD) return `unknown codec ${e.codec}`;
  if (e.codec === CODEC_NONE && e.rawSize !== e.storedSize)
    return `codec none but raw_size ${e.rawSize} != stored_size ${e.storedSize}`;
  if (e.rank < 1 || e.rank > 4) return `rank ${e.rank} is not 1..4`;
  for (let i = e.rank; i < 4; ++i) if (e.dims[i] !== 1) return `unused dim ${i} is ${e.dims[i]}, not 1`;
  if (e.channels < 1) return 'channels is 0';
  if (e.elementType > ELEM_STRUCT) {
    if (KNOWN_KINDS.includes(e.kind)) return `unknown element type ${e.elementType}`;
    return null; // a newer minor's kind with a newer type: listed, not interpreted
  }
  const es = elementSize(e.elementType);
  if (es !== 0) {
    let n = BigInt(es) * BigInt(e.channels);
    for (let i = 0; i < e.rank; ++i) {
      n *= BigInt(e.dims[i]!);
      if (n >= U64_LIMIT) return `dims ${dimsString(e)} overflow`;
    }
    if (n !== e.rawSize)
      return `dims ${dimsString(e)} x ${e.channels} channels x ${elementName(e.elementType)} = ${n} bytes, but raw_size is ${e.rawSize}`;
  } else if (e.elementType === ELEM_STRUCT) {
    if (e.dims[0] === 0 ? e.rawSize !== 0n : e.rawSize % BigInt(e.dims[0]) !== 0n)
      return `struct section raw_size ${e.rawSize} is not a multiple of the record count ${e.dims[0]}`;
  }
  return kindShape(e);
}
