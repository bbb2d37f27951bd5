// Views of the GPU-ready sections of format 1.2 (SPEC.md "LABL", "GRAD", "BRCK") and of BNDY:
// what a player uploads as it reads it. Each checks the entry's shape against the volume and the
// object count before decoding, then the payload's own rules (format/src/pack_gpu.cpp,
// pack_view_opacity.cpp read_boundary).
import { corrupt, PackError } from './errors';
import * as C from './contract';
import { brickGridDims, ELEM_BYTES, ELEM_U8, MAX_BRICK_SIZE, MIN_BRICK_SIZE } from './format';
import type { Pack, SectionEntry } from './reader';
import type { BrickView } from './sections';
import { readViewSection, typed, viewName, type ViewOptions } from './view_common';
import { brickPayloadSize } from './shape';
import { coords, stdFloat } from './util';

function fault(kind: string, what: string): PackError {
  return corrupt(`${kind} section: ${what}`);
}
function dimsText(d: readonly number[]): string {
  return `${d[0]}x${d[1]}x${d[2]}`;
}

/** A per-voxel u8 section with `channels`: its shape against `dims`, then its decoded payload. */
function readVoxelSection(p: Pack, e: SectionEntry, channels: number, dims: readonly number[], opts?: ViewOptions): Uint8Array {
  const kind = e.kind;
  if (e.elementType !== ELEM_U8 || e.channels !== channels || e.rank !== 3)
    throw fault(kind, `needs element type u8, ${channels} channel(s), rank 3`);
  if (e.dims[0] !== dims[0] || e.dims[1] !== dims[1] || e.dims[2] !== dims[2])
    throw fault(kind, `dims ${dimsText(e.dims)} differ from the SVOL dims ${dimsText(dims)}`);
  const bytes = dims[0]! * dims[1]! * dims[2]! * channels; // < 2^37: exact
  if (e.rawSize !== bytes) throw fault(kind, `raw_size ${e.rawSizeBig} is not ${bytes} (dims x channels)`);
  const data = p.decode(e, { verify: opts?.verify ?? true });
  if (data.length !== bytes) throw fault(kind, `decoded ${data.length} bytes, expected ${bytes}`);
  return data;
}

/**
 * LABL: OBJS index + 1 per voxel (x fastest), each <= objectCount. Null without LABL (and without
 * MASK, GRAD and BRCK: a 1.0/1.1 pack). LABL exists exactly when MASK does (SPEC.md section 8).
 */
export function readLabels(p: Pack, dims: [number, number, number], objectCount: number, opts?: ViewOptions): Uint8Array | null {
  const e = p.find('LABL');
  const mask = p.find('MASK');
  if (!e) {
    if (mask && (p.find('GRAD') || p.find('BRCK'))) throw corrupt('LABL must exist exactly when MASK does (SPEC.md section 8)');
    return null;
  }
  if (!mask) throw corrupt('LABL must exist exactly when MASK does (SPEC.md section 8)');
  const texels = readVoxelSection(p, e, 1, dims, opts);
  for (let i = 0; i < texels.length; ++i)
    if (texels[i]! > objectCount) throw fault('LABL', `byte ${i} names object ${texels[i]} of ${objectCount}`);
  return texels;
}

/** GRAD: RGBA8 per voxel (unit world gradient * 0.5 + 0.5, |g|). Null without GRAD. */
export function readGradients(p: Pack, dims: [number, number, number], opts?: ViewOptions): Uint8Array | null {
  const e = p.find('GRAD');
  if (!e) return null;
  return readVoxelSection(p, e, 4, dims, opts);
}

/** BRCK: value range and objects per brick, sizes, offsets and objects checked. Null without BRCK. */
export function readBricks(p: Pack, dims: [number, number, number], objectCount: number, opts?: ViewOptions): BrickView | null {
  const e = p.find('BRCK');
  if (!e) return null;
  const brick = e.params[0]!, entries = e.params[1]!;
  if (brick < MIN_BRICK_SIZE || brick > MAX_BRICK_SIZE)
    throw fault('BRCK', `params[0]: brick size ${brick} outside ${MIN_BRICK_SIZE}..${MAX_BRICK_SIZE}`);
  const grid = brickGridDims(dims, brick);
  if (e.elementType !== ELEM_BYTES || e.rank !== 3 || e.dims[0] !== grid[0] || e.dims[1] !== grid[1] || e.dims[2] !== grid[2])
    throw fault('BRCK', `needs element type bytes, rank 3 and dims ${dimsText(grid)} (SVOL dims / brick size ${brick}), has ${dimsText(e.dims)}`);
  const count = grid[0] * grid[1] * grid[2];
  const size = Number(brickPayloadSize(BigInt(count), BigInt(entries)));
  if (e.rawSize !== size)
    throw fault('BRCK', `raw_size ${e.rawSizeBig} is not ${size} (${count} bricks, ${entries} object entries)`);
  if (entries > 0 && !p.find('LABL')) throw fault('BRCK', 'lists objects but the pack has no LABL');
  const payload = p.decode(e, { verify: opts?.verify ?? true });
  if (payload.length !== size) throw fault('BRCK', `payload of ${payload.length} bytes, expected ${size}`);
  const offsetsAt = count * 4, objectsAt = offsetsAt + (count + 1) * 4;
  const ranges = typed(payload.subarray(0, offsetsAt), Uint16Array).slice();
  const offsets = typed(payload.subarray(offsetsAt, objectsAt), Uint32Array).slice();
  const objects = payload.slice(objectsAt, objectsAt + entries);
  for (let i = 0; i < count; ++i)
    if (ranges[2 * i]! > ranges[2 * i + 1]!) throw fault('BRCK', `brick ${i} (byte ${4 * i}): min > max`);
  if (offsets[0] !== 0 || offsets[count] !== entries)
    throw fault('BRCK', `offsets must start at 0 and end at params[1] = ${entries} (byte ${offsetsAt})`);
  for (let i = 0; i < count; ++i) {
    const a = offsets[i]!, b = offsets[i + 1]!;
    if (b < a || b > entries) throw fault('BRCK', `offset ${i + 1} (byte ${offsetsAt + 4 * (i + 1)}) decreases or passes the end`);
    for (let k = a; k < b; ++k)
      if (objects[k] === 0 || objects[k]! > objectCount || (k > a && objects[k]! <= objects[k - 1]!))
        throw fault('BRCK', `object entry ${k} (byte ${objectsAt + k}) is ${objects[k]}: objects are 1..${objectCount}, strictly ascending per brick`);
  }
  return { brick, dims: grid, ranges, offsets, objects };
}

/**
 * BNDY: RG8 per voxel (object = OBJS index + 1, margin | mixed flag), value_range (0, max) with
 * max <= objectCount, every object byte <= max, every margin 1..127. Null without BNDY. BNDY needs
 * SVOL and MASK (SPEC.md section 8). (The mixed flags are validation's, not checked here.)
 */
export function readBoundary(p: Pack, dims: [number, number, number], objectCount: number, opts?: ViewOptions): Uint8Array | null {
  const e = p.find('BNDY');
  if (!e) return null;
  const name = viewName(e);
  if (e.elementType !== ELEM_U8 || e.channels !== 2 || e.rank !== 3)
    throw corrupt(`${name}: BNDY must be u8 with 2 channels (object, margin), rank 3 (dims = volume dims)`);
  const top = e.valueRange[1];
  if (e.valueRange[0] !== 0 || !(top >= 0 && top <= 255 && top === Math.floor(top)))
    throw corrupt(`${name}: BNDY value_range must be (0, the largest object value 0..255), is (${stdFloat(e.valueRange[0])}, ${stdFloat(top)})`);
  for (let i = 0; i < 3; ++i)
    if (e.dims[i] !== dims[i])
      throw corrupt(`${name}: BNDY dims ${coords(e.dims[0], e.dims[1], e.dims[2])} differ from SVOL dims ${coords(dims[0], dims[1], dims[2])}`);
  if (!p.find('MASK') || !p.find('SVOL'))
    throw corrupt(`${name}: BNDY needs SVOL and MASK sections (it refines the mask's objects)`);
  const max = top;
  if (max > objectCount)
    throw corrupt(`${name}: BNDY names object ${max} but OBJS holds ${objectCount} objects (value_range max, entry byte ${C.SectionEntry.value_range + 4})`);
  const texels = readViewSection(p, e, opts);
  for (let i = 0; i < texels.length; i += 2) {
    const at = () => `voxel ${i / 2} (payload byte ${i})`;
    if (texels[i]! > max) throw corrupt(`${name}: ${at()}: object ${texels[i]} exceeds value_range max ${max}`);
    if ((texels[i + 1]! & C.kBoundaryMarginMask) === 0) throw corrupt(`${name}: ${at()}: margin is 0 (must be 1..${C.kBoundaryMarginMask})`);
  }
  return texels;
}
