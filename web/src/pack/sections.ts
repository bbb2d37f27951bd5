// Typed, validated views of a pack's sections (SPEC.md section 7, and the rules of section 8 that
// tie a section to the ones it is read with). Each read function decodes its section, checks
// what its users rely on, and throws a PackError naming the section (FourCC), the field and the
// byte; the messages follow limner/pack_views.h and limner/pack_gpu.h (format/src/pack_view_*.cpp,
// pack_gpu.cpp). A view only exists when its section is sound.
import * as C from './contract';
import { corrupt } from './errors';
import {
  atlasLayers, cubeCount, cubeFaces, ELEM_F32, ELEM_STRUCT, ELEM_U16, ELEM_U8, elementSize,
  FEATURE_ATLAS_GUTTER, MAX_ATLAS_GUTTER, MAX_ATLAS_SETS, MAX_ATLAS_SLOT_SIZE, MAX_COLOURS,
  MAX_GRADIENT_BINS, MAX_OBJECTS, MAX_OPACITY_ENTRIES, MAX_OPACITY_TABLES, MAX_TILING_CELLS, MAX_VOLUME_VOXELS,
  MIN_COLOURS, MIN_OPACITY_ENTRIES, OBJECT_RECORD_SIZE, TILING_METRIC_SPACE, TILING_OBLIQUE, volumeGradientsDerived, volumeValueOffset,
} from './format';
import type { Pack } from './reader';
import { coords, stdFloat } from './util';
import { notFound, readViewSection, typed, viewError, type ViewOptions } from './view_common';

export type { ViewOptions } from './view_common';

export interface VolumeView {
  dims: [number, number, number];
  spacing: [number, number, number];
  elementType: 'u8' | 'u16' | 'f32';
  valueMin: number;
  valueMax: number;
  valueOffset: number;  // params[0]: a u8/u16 voxel s is the value s + valueOffset
  gradientsDerived: boolean;  // params[1] = 1: no GRAD; the player derives it
  data: Uint8Array | Uint16Array | Float32Array;
}

export interface ObjectRecord {
  label: number; flags: number; name: string; valueMin: number; valueMax: number; renderScale: number; ambient: number;
  diffuse: number; opacity: number; silhouetteRgb: [number, number, number]; silhouetteStrength: number;
  atlasSet: number; cubeSize: number; opacityTf: number; textureSource: number;
  inputHash: bigint; // u64 at record byte 112 (rebake reuse; informational)
}
export const ObjectFlags = { visible: C.kObjectVisible, byValueRange: C.kObjectByValueRange, hasCubes: C.kObjectHasCubes } as const;

export interface AtlasView {
  dims: [number, number, number]; slotSize: number; setCount: number; colours: number; layersPerSet: number; gutter: number;
  data: Uint8Array;
}
export interface TilingView { dims: [number, number, number]; colours: number; seed: number; oblique: boolean; metric: boolean; cubes: Uint16Array; }
export interface OpacityView { entries: number; gradientBins: number; tables: number; values: Float32Array; }
export interface BrickView {
  brick: number; dims: [number, number, number];
  ranges: Uint16Array; // 2 per brick: min, max
  offsets: Uint32Array; // count + 1
  objects: Uint8Array;
}

const textDecoder = new TextDecoder('utf-8');
// ---- SVOL ----

export function readVolume(p: Pack, opts?: ViewOptions): VolumeView {
  const e = p.find('SVOL');
  if (!e) throw notFound('SVOL');
  const t = e.elementType;
  if ((t !== ELEM_U8 && t !== ELEM_U16 && t !== ELEM_F32) || e.channels !== 1 || e.rank !== 3)
    throw viewError(e, 'element type (entry byte 9) must be u8, u16 or f32 with 1 channel, rank 3');
  let voxels = 1;
  for (let i = 0; i < 3; ++i) {
    if (e.dims[i] === 0) throw viewError(e, `dims[${i}] (entry byte ${C.SectionEntry.dims + 4 * i}) is 0`);
    voxels *= e.dims[i]!;
    if (voxels > MAX_VOLUME_VOXELS)
      throw viewError(e, `dims ${coords(e.dims[0], e.dims[1], e.dims[2])} exceed ${MAX_VOLUME_VOXELS} voxels (pack::kMaxVolumeVoxels)`);
  }
  if (e.rawSize !== voxels * elementSize(t)) throw viewError(e, `raw_size ${e.rawSizeBig} is not dims x element size`);
  for (let i = 0; i < 3; ++i)
    if (!(Number.isFinite(e.spacing[i]) && e.spacing[i]! > 0))
      throw viewError(e, `spacing[${i}] (entry byte ${C.SectionEntry.spacing + 4 * i}) must be finite and > 0`);
  const [lo, hi] = e.valueRange;
  if (!(Number.isFinite(lo) && Number.isFinite(hi) && lo <= hi))
    throw viewError(e, 'value_range (entry byte 80) must be finite with min <= max');
  const bytes = readViewSection(p, e, opts);
  const data = t === ELEM_U8 ? bytes : t === ELEM_U16 ? typed(bytes, Uint16Array) : typed(bytes, Float32Array);
  return {
    dims: [e.dims[0], e.dims[1], e.dims[2]], spacing: [...e.spacing], elementType: t === ELEM_U8 ? 'u8' : t === ELEM_U16 ? 'u16' : 'f32',
    valueMin: lo, valueMax: hi, valueOffset: volumeValueOffset(e.params),
    gradientsDerived: volumeGradientsDerived(e.params), data,
  };
}

/** Validation only: every voxel lies in [valueMin, valueMax] (f32: and is finite). */
export function checkVolumeValues(p: Pack, v: VolumeView): void {
  const e = p.find('SVOL')!;
  const size = v.elementType === 'u8' ? 1 : v.elementType === 'u16' ? 2 : 4;
  for (let i = 0; i < v.data.length; ++i) {
    const x = v.data[i]! + v.valueOffset;
    if (!(x >= v.valueMin && x <= v.valueMax))
      throw viewError(e, `voxel ${i} (payload byte ${i * size}) is ${stdFloat(x)}, outside value_range [${stdFloat(v.valueMin)}, ${stdFloat(v.valueMax)}]`);
  }
}

// ---- OBJS ----

const R = C.ObjectParams;  // record byte offsets, generated from pack_format.h
const FLOAT_FIELDS: [string, number][] = [
  ['value_min', R.value_min], ['value_max', R.value_max], ['render_scale', R.render_scale], ['ambient', R.ambient],
  ['diffuse', R.diffuse], ['opacity', R.opacity], ['silhouette_rgb[0]', R.silhouette_rgb],
  ['silhouette_rgb[1]', R.silhouette_rgb + 4], ['silhouette_rgb[2]', R.silhouette_rgb + 8],
  ['silhouette_strength', R.silhouette_strength],
];

/** The OBJS records, or null without an OBJS section. */
export function readObjects(p: Pack, opts?: ViewOptions): ObjectRecord[] | null {
  return readObjectTable(p, opts)?.records ?? null;
}

/** readObjects with the record size (info reports it). */
export function readObjectTable(p: Pack, opts?: ViewOptions): { records: ObjectRecord[]; recordSize: number } | null {
  const e = p.find('OBJS');
  if (!e) return null;
  const count = e.dims[0];
  if (e.elementType !== ELEM_STRUCT || e.rank !== 1) throw viewError(e, 'element type (entry byte 9) must be struct, rank 1');
  if (count === 0) throw viewError(e, `dims[0] (entry byte 48) is 0: a pack with OBJS holds 1..${MAX_OBJECTS} objects`);
  if (count > MAX_OBJECTS)
    throw viewError(e, `dims[0] (entry byte ${C.SectionEntry.dims}): ${count} objects, more than the ${MAX_OBJECTS} a pack may hold (pack::kMaxObjects: label textures hold an object index + 1 in 8 bits)`);
  const raw = e.rawSizeBig, n = BigInt(count);
  if (raw % n || raw / n < BigInt(OBJECT_RECORD_SIZE) || raw / n > 0xffffffffn)
    throw viewError(e, `raw_size ${e.rawSizeBig} is not ${count} records of at least ${OBJECT_RECORD_SIZE} bytes`);
  const data = readViewSection(p, e, opts);
  const recordSize = e.rawSize / count;
  const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const records: ObjectRecord[] = [];
  const owner = new Map<number, number>();
  for (let i = 0; i < count; ++i) {
    const at = i * recordSize; // the first 160 bytes of the record; a newer minor's fields follow
    const where = `object ${i} (payload byte ${at})`;
    const nameBytes = data.subarray(at + R.name, at + R.value_min);
    const nul = nameBytes.indexOf(0);
    if (nul < 0) throw viewError(e, `${where}: name (record byte ${R.name}) is not NUL-terminated`);
    const name = textDecoder.decode(nameBytes.subarray(0, nul));
    const named = `${where} "${name}"`;
    for (const [field, off] of FLOAT_FIELDS)
      if (!Number.isFinite(dv.getFloat32(at + off, true))) throw viewError(e, `${named}: ${field} is not finite`);
    const f = (off: number) => dv.getFloat32(at + off, true);
    const u = (off: number) => dv.getUint32(at + off, true);
    const o: ObjectRecord = {
      label: u(R.label), flags: u(R.flags), name, valueMin: f(R.value_min), valueMax: f(R.value_max),
      renderScale: f(R.render_scale), ambient: f(R.ambient), diffuse: f(R.diffuse), opacity: f(R.opacity),
      silhouetteRgb: [f(R.silhouette_rgb), f(R.silhouette_rgb + 4), f(R.silhouette_rgb + 8)],
      silhouetteStrength: f(R.silhouette_strength), atlasSet: u(R.atlas_set), cubeSize: u(R.cube_size),
      opacityTf: u(R.opacity_tf), textureSource: u(R.texture_source), inputHash: dv.getBigUint64(at + R.input_hash, true),
    };
    if ((o.flags & ObjectFlags.hasCubes) && !(o.renderScale > 0 && o.cubeSize > 0))
      throw viewError(e, `${named}: has cubes but render_scale (record byte ${R.render_scale}) or cube_size (record byte ${R.cube_size}) is not positive`);
    records.push(o);
    if (o.flags & ObjectFlags.byValueRange) continue;
    if (o.label === 0) throw viewError(e, `${named}: label (record byte 0) is 0, the background`);
    const first = owner.get(o.label);
    if (first !== undefined) throw viewError(e, `${named}: label ${o.label} is also object ${first}'s`);
    owner.set(o.label, i);
  }
  return { records, recordSize };
}

// ---- ATLS ----

function param(index: number, name: string): string {
  return `params[${index}] (${name}, entry byte ${C.SectionEntry.params + 4 * index})`;
}

/** The cube atlas, or null without ATLS. With `objects`, every record with cubes names a set < M with C + 2G <= S. */
export function readAtlas(p: Pack, objects: ObjectRecord[] | null, opts?: ViewOptions): AtlasView | null {
  const e = p.find('ATLS');
  if (!e) {
    if (objects?.some((o) => o.flags & ObjectFlags.hasCubes))
      throw corrupt('OBJS has objects with cubes but the pack has no ATLS section');
    return null;
  }
  const [S, M, k, L, G] = e.params as [number, number, number, number, number];
  if (e.elementType !== ELEM_U8 || e.channels !== 4 || e.rank !== 3) throw viewError(e, 'must be u8 RGBA (4 channels), rank 3');
  if (G > MAX_ATLAS_GUTTER) throw viewError(e, `${param(4, 'gutter G')} is ${G}, not 0 or 1`);
  if (G > 0 && !(p.requiredFeatures & FEATURE_ATLAS_GUTTER))
    throw viewError(e, `${param(4, 'gutter G')} is 1 but the header does not require the atlas-gutter feature`);
  if (S < 1 + 2 * G || S > MAX_ATLAS_SLOT_SIZE)
    throw viewError(e, `${param(0, 'slot size S')} is ${S}, not ${1 + 2 * G}..${MAX_ATLAS_SLOT_SIZE} (pack::kMaxAtlasSlotSize)`);
  if (M < 1 || M > MAX_ATLAS_SETS) throw viewError(e, `${param(1, 'sets M')} is ${M}, not 1..${MAX_ATLAS_SETS}`);
  if (k < MIN_COLOURS || k > MAX_COLOURS) throw viewError(e, `${param(2, 'colours k')} is ${k}, not ${MIN_COLOURS}..${MAX_COLOURS}`);
  if (L !== atlasLayers(k)) throw viewError(e, `${param(3, 'layers L')} is ${L}, not ceil(k^4 / 16) = ${atlasLayers(k)}`);
  if (e.dims[0] !== 4 * S || e.dims[1] !== 4 * S || e.dims[2] !== M * L * S)
    throw viewError(e, `dims ${coords(e.dims[0], e.dims[1], e.dims[2])} (entry byte 48) are not 4S x 4S x M*L*S = ${coords(4 * S, 4 * S, M * L * S)}`);
  if (e.rawSize !== e.dims[0] * e.dims[1] * e.dims[2] * 4) throw viewError(e, `raw_size ${e.rawSizeBig} is not dims x 4`);
  if (objects)
    objects.forEach((o, i) => {
      if (!(o.flags & ObjectFlags.hasCubes)) return;
      const at = `OBJS object ${i} "${o.name}"`;
      if (o.atlasSet >= M) throw viewError(e, `${at}: atlas_set ${o.atlasSet} but the atlas holds ${M} sets`);
      if (o.cubeSize + 2 * G > S)
        throw viewError(e, `${at}: cube_size ${o.cubeSize}${G ? ' with its gutter' : ''} exceeds the slot size ${S}`);
    });
  const data = readViewSection(p, e, opts);
  return { dims: [e.dims[0], e.dims[1], e.dims[2]], slotSize: S, setCount: M, colours: k, layersPerSet: L, gutter: G, data };
}

// ---- TILE ----

/** The cube tiling, or null without TILE: cubes < k^4, neighbouring faces match; with `atlas`, k equals its k. */
export function readTiling(p: Pack, atlas: AtlasView | null, opts?: ViewOptions): TilingView | null {
  const e = p.find('TILE');
  if (!e) return null;
  const k = e.params[2]!;
  if (k < MIN_COLOURS || k > MAX_COLOURS)
    throw viewError(e, `params[2] (colours k, entry byte 96) is ${k}, not ${MIN_COLOURS}..${MAX_COLOURS}`);
  const want = cubeCount(k) <= 256 ? ELEM_U8 : ELEM_U16;
  if (e.elementType !== want || e.channels !== 1 || e.rank !== 3)
    throw viewError(e, `with ${cubeCount(k)} cubes the element type (entry byte 9) must be ${want === ELEM_U8 ? 'u8' : 'u16'}, 1 channel, rank 3`);
  if (atlas && atlas.colours !== k) throw viewError(e, `params[2] (colours k) is ${k} but ATLS has ${atlas.colours}`);
  const [X, Y, Z] = [e.dims[0], e.dims[1], e.dims[2]];
  const cells = X * Y * Z;
  if (cells === 0 || cells > MAX_TILING_CELLS)
    throw viewError(e, `dims ${coords(X, Y, Z)} hold ${cells} cells, not 1..${MAX_TILING_CELLS} (pack::kMaxTilingCells)`);
  if (e.rawSize !== cells * elementSize(want)) throw viewError(e, `raw_size ${e.rawSizeBig} is not cells x element size`);
  const bytes = readViewSection(p, e, opts);
  const cubes = want === ELEM_U8 ? Uint16Array.from(bytes) : typed(bytes, Uint16Array).slice();
  const n = cubeCount(k);
  for (let i = 0; i < cells; ++i)
    if (cubes[i]! >= n)
      throw viewError(e, `cell ${i} (payload byte ${i * elementSize(want)}) holds cube ${cubes[i]} of a ${n}-cube set`);
  // SPEC.md TILE validity: the -x, -y, -z face of every cell matches its neighbour's opposite face.
  const faces = Array.from({ length: n }, (_, c) => cubeFaces(c, k));
  for (let z = 0; z < Z; ++z)
    for (let y = 0; y < Y; ++y)
      for (let x = 0; x < X; ++x) {
        const i = x + X * (y + Y * z);
        const f = faces[cubes[i]!]!;
        let axis = '', mine = 0, theirs = 0;
        if (x > 0 && (theirs = faces[cubes[i - 1]!]!.posX) !== f.negX) (axis = 'x'), (mine = f.negX);
        else if (y > 0 && (theirs = faces[cubes[i - X]!]!.posY) !== f.negY) (axis = 'y'), (mine = f.negY);
        else if (z > 0 && (theirs = faces[cubes[i - X * Y]!]!.posZ) !== f.negZ) (axis = 'z'), (mine = f.negZ);
        if (axis)
          throw viewError(e, `cell ${coords(x, y, z)} (cube ${cubes[i]}): its -${axis} face has colour ${mine} but the neighbour's +${axis} face has ${theirs} (SPEC.md TILE validity)`);
      }
  return { dims: [X, Y, Z], colours: k, seed: e.params[3]!, oblique: e.params[4] === TILING_OBLIQUE, metric: e.params[5] === TILING_METRIC_SPACE, cubes };
}

// ---- OTFN ----

/** The opacity transfer functions, or null without OTFN; with `objects`, every opacity_tf < T. */
export function readOpacity(p: Pack, objects: ObjectRecord[] | null, opts?: ViewOptions): OpacityView | null {
  const e = p.find('OTFN');
  if (!e) return null;
  if (e.elementType !== ELEM_F32 || e.channels !== 1 || (e.rank !== 2 && e.rank !== 3))
    throw viewError(e, 'must be f32, 1 channel, rank 2 (entries, tables) or 3 (entries, gradient bins, tables)');
  const entries = e.dims[0], bins = e.rank === 3 ? e.dims[1] : 1, tables = e.dims[e.rank - 1]!;
  if (entries < MIN_OPACITY_ENTRIES || entries > MAX_OPACITY_ENTRIES)
    throw viewError(e, `dims[0] (entries, entry byte 48) is ${entries}, not ${MIN_OPACITY_ENTRIES}..${MAX_OPACITY_ENTRIES}`);
  if (bins < 1 || bins > MAX_GRADIENT_BINS)
    throw viewError(e, `dims[1] (gradient bins, entry byte 52) is ${bins}, not 1..${MAX_GRADIENT_BINS}`);
  if (tables < 1 || tables > MAX_OPACITY_TABLES)
    throw viewError(e, `dims[${e.rank - 1}] (tables) is ${tables}, not 1..${MAX_OPACITY_TABLES}`);
  if (e.rawSize !== entries * bins * tables * 4) throw viewError(e, `raw_size ${e.rawSizeBig} is not entries x bins x tables x 4`);
  if (objects)
    objects.forEach((o, i) => {
      if (o.opacityTf >= tables)
        throw viewError(e, `OBJS object ${i} "${o.name}": opacity_tf ${o.opacityTf} but OTFN holds ${tables} tables`);
    });
  const values = typed(readViewSection(p, e, opts), Float32Array);
  for (let i = 0; i < values.length; ++i)
    if (!(values[i]! >= 0 && values[i]! <= 1))
      throw viewError(e, `opacity entry ${i} (payload byte ${4 * i}) is ${stdFloat(values[i]!)}, not in [0, 1]`);
  return { entries, gradientBins: bins, tables, values };
}

export { readBoundary, readBricks, readGradients, readLabels } from './sections_gpu';
