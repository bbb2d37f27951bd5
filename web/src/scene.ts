// CPU side of a loaded pack, in the layout the GPU textures take (the web twin of
// runtime/src/scene.cpp). Everything comes from the section views of ./pack; nothing here
// touches WebGL, so the reader tests and the renderer share it.
import {
  Pack, PackError, ObjectFlags, readVolume, readObjects, readAtlas, readTiling, readOpacity, readLabels,
  readGradients, readBricks, readBoundary, readViews,
  type ObjectRecord, type AtlasView, type TilingView, type BrickView, type NamedView,
} from './pack';
import { kKindMask, kStreamOrder } from './pack/contract';
import { fourccString } from './pack/util';

export const kValueLutSize = 1024;  // value -> object lookup for value-range objects (as the runtime)

export interface Scene {
  name: string;
  dims: [number, number, number];
  spacing: [number, number, number];
  valueMin: number;
  valueMax: number;
  valueOffset: number;  // SVOL params[0]: a volume8/volume16 texel s (not normalised) is the value s + valueOffset
  // The volume as the GPU takes it: u8 as stored (R8), or 0..65535 normalised values (u16 as
  // stored; f32 normalised here, as the runtime does, since ES cannot filter R32F everywhere).
  volume8: Uint8Array | null;
  volume16: Uint16Array | null;
  volume16Normalised: boolean;  // true: volume16 already holds normalised values (f32 packs)
  labels: Uint8Array | null;    // LABL: object index + 1 per voxel
  gradients: Uint8Array | null; // GRAD: RGBA8 per voxel; null where the renderer derives it (SVOL params[1] = 1)
  bricks: BrickView;            // BRCK
  boundary: Uint8Array | null;  // BNDY: RG8 per voxel
  atlas: AtlasView | null;
  tiling: TilingView | null;
  objects: ObjectRecord[];
  tf: { entries: number; gradientBins: number; tables: number; values: Float32Array };
  hasValueObjects: boolean;
  views: NamedView[];
  viewsError: string | null;  // a refused VIEW section: the pack still renders (SPEC VIEW)
}

function clampFinite(v: number, lo: number, hi: number, fallback: number): number {
  return Number.isFinite(v) ? Math.min(Math.max(v, lo), hi) : fallback;
}

// Render parameters clamped as the runtime's load_objects does, so both players draw alike.
function fixObject(o: ObjectRecord): ObjectRecord {
  let renderScale = clampFinite(o.renderScale, 1 / 64, 4096, 1);
  if (renderScale <= 0) renderScale = 1;
  return {
    ...o,
    renderScale,
    ambient: clampFinite(o.ambient, 0, 16, 0.3),
    diffuse: clampFinite(o.diffuse, 0, 16, 0.7),
    opacity: clampFinite(o.opacity, 0, 1024, 1),
    silhouetteRgb: o.silhouetteRgb.map((c) => clampFinite(c, 0, 1, 0)) as [number, number, number],
    silhouetteStrength: clampFinite(o.silhouetteStrength, 0, 1, 0),
  };
}

function bareVolumeObject(valueMin: number, valueMax: number): ObjectRecord {
  return {
    label: 0, flags: ObjectFlags.visible | ObjectFlags.byValueRange, name: 'volume', valueMin, valueMax,
    renderScale: 1, ambient: 0.3, diffuse: 0.7, opacity: 1, silhouetteRgb: [0, 0, 0], silhouetteStrength: 0,
    atlasSet: 0, cubeSize: 0, opacityTf: 0, textureSource: 0, inputHash: 0n,
  };
}

function needsUpgrade(pack: Pack, what: string): PackError {
  return new PackError('unsupported_version',
    `pack format ${pack.versionMajor}.${pack.versionMinor} has no ${what} section (GPU-ready data, format 1.2); ` +
    `run \`limner-bake upgrade ${pack.name} NEW.limner\` to add it without re-baking`);
}

// Normalised 0..65535 values of an f32 volume (format's normalised_values).
function normaliseF32(data: Float32Array, lo: number, hi: number): Uint16Array {
  const out = new Uint16Array(data.length);
  const scale = 65535 / (hi - lo);
  for (let i = 0; i < data.length; ++i) {
    const x = data[i];
    out[i] = Number.isFinite(x) ? Math.min(Math.max((x - lo) * scale + 0.5, 0), 65535) : 0;
  }
  return out;
}

/**
 * The kinds loadScene reads: the stream order up to MASK (SPEC.md "Streaming"). A download can be
 * drawn once these have arrived; MASK, META and kinds this reader does not know are never drawn.
 */
export const SCENE_KINDS: ReadonlySet<string> = new Set(kStreamOrder.slice(0, kStreamOrder.indexOf(kKindMask)).map(fourccString));

/** The checksums of the sections loadScene does not read (the C API checks every one at open). */
export function verifyUndrawn(pack: Pack): void {
  for (const e of pack.entries) if (!SCENE_KINDS.has(e.kind)) pack.verify(e);
}

// Reads and checks everything the player draws, the checksums of those sections included (the
// rest: verifyUndrawn). Errors are PackErrors naming the section and the field or byte.
export function loadScene(pack: Pack, phases?: Record<string, number>): Scene {
  let t = performance.now();
  const lap = (name: string) => {
    const now = performance.now();
    if (phases) phases[name] = now - t;
    t = now;
  };
  for (const e of pack.entries) if (SCENE_KINDS.has(e.kind)) pack.verify(e);  // once; the views below skip it
  lap('verify checksums');
  const nv = { verify: false };
  const v = readVolume(pack, nv);
  lap('SVOL');
  let lo = v.valueMin, hi = v.valueMax;
  if (hi === lo) hi = lo + 1;
  const records = readObjects(pack, nv);
  const objects = records ? records.map(fixObject) : [bareVolumeObject(lo, hi)];
  const opacity = readOpacity(pack, records, nv);
  const tf = opacity ?? { entries: 256, gradientBins: 1, tables: 1, values: Float32Array.from({ length: 256 }, (_, i) => i / 255) };
  if (!opacity) for (const o of objects) o.opacityTf = 0;

  let atlas: AtlasView | null = null, tiling: TilingView | null = null;
  if (objects.some((o) => o.flags & ObjectFlags.hasCubes)) {
    if (!pack.find('ATLS') || !pack.find('TILE'))
      throw new PackError('not_found', 'objects use cubes but the pack lacks an ATLS or TILE section');
    atlas = readAtlas(pack, records ?? [], nv);
    tiling = atlas ? readTiling(pack, atlas, nv) : null;
  }
  lap('OBJS, OTFN, ATLS, TILE');

  const segmented = objects.some((o) => !(o.flags & ObjectFlags.byValueRange));
  let labels: Uint8Array | null = null;
  if (segmented || pack.find('MASK')) {
    if (!pack.find('LABL')) throw needsUpgrade(pack, 'LABL');
    labels = readLabels(pack, v.dims, objects.length, nv);
  }
  lap('LABL');
  let gradients: Uint8Array | null = null;
  if (v.gradientsDerived) {
    if (pack.find('GRAD')) throw new PackError('corrupt', 'GRAD section: present, but SVOL params[1] says the player derives the gradients');
  } else {
    if (!pack.find('GRAD')) throw needsUpgrade(pack, 'GRAD');
    gradients = readGradients(pack, v.dims, nv)!;
  }
  if (!pack.find('BRCK')) throw needsUpgrade(pack, 'BRCK');
  lap('GRAD');
  const bricks = readBricks(pack, v.dims, objects.length, nv)!;
  lap('BRCK');
  const boundary = readBoundary(pack, v.dims, objects.length, nv);
  lap('BNDY');
  if (boundary) {
    if (!labels) throw new PackError('corrupt', 'BNDY section: present but the pack has no LABL section');
    for (let i = 0; i < labels.length; ++i)
      if (boundary[2 * i] !== labels[i])
        throw new PackError('corrupt', `BNDY section: voxel ${i} (byte ${2 * i}): object ${boundary[2 * i]}, but LABL says object ${labels[i]}`);
  }

  let views: NamedView[] = [], viewsError: string | null = null;
  try {
    views = readViews(pack) ?? [];
  } catch (e) {
    viewsError = e instanceof Error ? e.message : String(e);
  }

  return {
    name: pack.name, dims: v.dims, spacing: v.spacing, valueMin: lo, valueMax: hi, valueOffset: v.valueOffset,
    volume8: v.elementType === 'u8' ? (v.data as Uint8Array) : null,
    volume16: v.elementType === 'u16' ? (v.data as Uint16Array) : v.elementType === 'f32' ? normaliseF32(v.data as Float32Array, lo, hi) : null,
    volume16Normalised: v.elementType === 'f32',
    labels, gradients, bricks, boundary, atlas, tiling, objects, tf,
    hasValueObjects: objects.some((o) => (o.flags & ObjectFlags.byValueRange) !== 0),
    views, viewsError,
  };
}

// What a renderer keeps once the voxels are on the GPU (as the runtime frees its voxel arrays
// after upload): every voxel array dropped, and with them the pack's bytes they are views of.
export function withoutVoxels(s: Scene): Scene {
  return {
    ...s, volume8: null, volume16: null, labels: null, gradients: null, boundary: null,
    atlas: s.atlas && { ...s.atlas, data: new Uint8Array(0) },
    tiling: s.tiling && { ...s.tiling, cubes: new Uint16Array(0) },
  };
}

// Value -> object index + 1 over the objects shown (SPEC OBJS: the first visible value-range
// record whose range holds the value).
export function buildValueLut(s: Scene, visible: boolean[]): Uint8Array {
  const lut = new Uint8Array(kValueLutSize);
  const range = s.valueMax - s.valueMin;
  for (let n = 0; n < kValueLutSize; ++n) {
    const v = s.valueMin + ((n + 0.5) / kValueLutSize) * range;
    for (let i = 0; i < s.objects.length; ++i) {
      const o = s.objects[i];
      if (visible[i] && (o.flags & ObjectFlags.byValueRange) && v >= o.valueMin && v <= o.valueMax) {
        lut[n] = i + 1;
        break;
      }
    }
  }
  return lut;
}

export function extent(s: Scene): [number, number, number] {
  return [s.dims[0] * s.spacing[0], s.dims[1] * s.spacing[1], s.dims[2] * s.spacing[2]];
}
