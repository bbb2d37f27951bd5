// The VIEW section (SPEC.md section 7 "VIEW"): named views as a small strict JSON schema. Unknown
// keys, wrong types and out-of-range values are refused with the JSON path, e.g.
// "VIEW.views[1].camera.eye: must be an array of 3 numbers". The checks, their order, the
// messages and the defaults follow the reference parser, view_section/src/view_section.cpp
// (nlohmann-json with 32-bit floats: numbers are compared as the float they read back as).
import { PackError } from './errors';
import { MAX_OBJECTS, MAX_VIEW_NAME_BYTES, MAX_VIEW_SECTION_BYTES, MAX_VIEWS, VIEW_SCHEMA_VERSION } from './format';
import { dumpJson, JsonSyntaxError, parseJson, type Json } from './json';
import type { Pack } from './reader';

export interface NamedView {
  name: string;
  mode: 'slice' | 'volume';
  camera?: { eye: number[]; target: number[]; up: number[]; fov: number };
  orbit?: { yaw: number; pitch: number; distance: number };
  plane?: { point: number[]; normal: number[] };
  slice?: { pan: [number, number]; zoom: number; rotation: number };
  clipPlanes: { point: number[]; normal: number[] }[];
  ellipsoid?: { center: number[]; radii: number[]; falloff: number };
  objects: {
    name: string; visible?: boolean; cutaway?: boolean; opacity?: number; renderScale?: number; ambient?: number;
    diffuse?: number; silhouetteRgb?: number[]; silhouetteStrength?: number;
  }[];
  light?: { direction: number[]; viewRelative: boolean };
  background?: number[];
  sampleDistance?: number;
}

class SchemaError extends Error {
  constructor(readonly code: 'corrupt' | 'unsupported_version', message: string) {
    super(message);
  }
}

function refuse(path: string, what: string, code: 'corrupt' | 'unsupported_version' = 'corrupt'): never {
  throw new SchemaError(code, `${path}: ${what}`);
}

const f32 = Math.fround;
const encoder = new TextEncoder();

function byteCompare(a: string, b: string): number {
  const x = encoder.encode(a), y = encoder.encode(b);
  for (let i = 0; i < Math.min(x.length, y.length); ++i) if (x[i] !== y[i]) return x[i]! - y[i]!;
  return x.length - y.length;
}

type Obj = Map<string, Json>;

/** Every key of `j` must be one of `allowed` (keys in std::map order: bytewise). */
function onlyKeys(j: Json, path: string, allowed: string[]): Obj {
  if (j.t !== 'obj') refuse(path, 'must be an object');
  for (const key of [...j.v.keys()].sort(byteCompare)) if (!allowed.includes(key)) refuse(`${path}.${key}`, 'unknown key');
  return j.v;
}

function number(j: Json | undefined, path: string): number {
  if (!j || j.t !== 'num') refuse(path, 'must be a number');
  const v = f32(j.v);
  if (!Number.isFinite(v)) refuse(path, 'must be finite');
  return v;
}

function numberIn(j: Json | undefined, path: string, lo: number, hi: number, range: string): number {
  const v = number(j, path);
  if (!(v >= f32(lo) && v <= f32(hi))) refuse(path, `must be ${range}`);
  return v;
}

function boolean(j: Json | undefined, path: string): boolean {
  if (!j || j.t !== 'bool') refuse(path, 'must be true or false');
  return j.v;
}

function numbers(j: Json | undefined, path: string, n: number): number[] {
  if (!j || j.t !== 'arr' || j.v.length !== n) refuse(path, `must be an array of ${n} numbers`);
  return j.v.map((x, i) => number(x, `${path}[${i}]`));
}

function nonzero3(j: Json | undefined, path: string): number[] {
  const v = numbers(j, path, 3);
  const len = f32(Math.sqrt(f32(f32(f32(v[0]! * v[0]!) + f32(v[1]! * v[1]!)) + f32(v[2]! * v[2]!))));
  if (len <= f32(1e-9)) refuse(path, 'must not be the zero vector');
  return v;
}

function nameProblem(name: string): string {
  const bytes = encoder.encode(name);
  if (bytes.length === 0) return 'a view name must not be empty';
  if (bytes.length > MAX_VIEW_NAME_BYTES)
    return `a view name has at most ${MAX_VIEW_NAME_BYTES} bytes, '${name}' has ${bytes.length}`;
  for (const c of bytes) if (c < 0x20 || c === 0x7f) return 'a view name must not contain control characters';
  return '';
}

function parsePlane(j: Json | undefined, path: string): { point: number[]; normal: number[] } {
  const o = onlyKeys(j ?? { t: 'null' }, path, ['point', 'normal']);
  if (!o.has('point') || !o.has('normal')) refuse(path, 'needs point and normal');
  return { point: numbers(o.get('point'), `${path}.point`, 3), normal: nonzero3(o.get('normal'), `${path}.normal`) };
}

function parseCamera(j: Json, path: string): NonNullable<NamedView['camera']> {
  const o = onlyKeys(j, path, ['eye', 'target', 'up', 'fov']);
  if (!o.has('eye') || !o.has('target')) refuse(path, 'needs eye and target');
  const eye = numbers(o.get('eye'), `${path}.eye`, 3);
  const target = numbers(o.get('target'), `${path}.target`, 3);
  if (eye.every((x, i) => x === target[i])) refuse(path, 'eye and target coincide');
  const up = o.has('up') ? nonzero3(o.get('up'), `${path}.up`) : [0, 0, 1];
  const fov = o.has('fov') ? numberIn(o.get('fov'), `${path}.fov`, 1, 179, '1..179 degrees') : 30;
  return { eye, target, up, fov };
}

function parseOrbit(j: Json, path: string): NonNullable<NamedView['orbit']> {
  const o = onlyKeys(j, path, ['yaw', 'pitch', 'distance']);
  const yaw = o.has('yaw') ? number(o.get('yaw'), `${path}.yaw`) : 60;
  const pitch = o.has('pitch') ? numberIn(o.get('pitch'), `${path}.pitch`, -89, 89, '-89..89 degrees') : 25;
  const distance = o.has('distance') ? numberIn(o.get('distance'), `${path}.distance`, 0.01, 100, '0.01..100') : 1;
  return { yaw, pitch, distance };
}

function parseSlice(j: Json, path: string): NonNullable<NamedView['slice']> {
  const o = onlyKeys(j, path, ['pan', 'zoom', 'rotation']);
  const pan = o.has('pan') ? (numbers(o.get('pan'), `${path}.pan`, 2) as [number, number]) : ([0, 0] as [number, number]);
  const zoom = o.has('zoom') ? numberIn(o.get('zoom'), `${path}.zoom`, 1e-3, 1e3, '0.001..1000') : 1;
  const rotation = o.has('rotation') ? number(o.get('rotation'), `${path}.rotation`) : 0;
  return { pan, zoom, rotation };
}

function parseEllipsoid(j: Json, path: string): NonNullable<NamedView['ellipsoid']> {
  const o = onlyKeys(j, path, ['center', 'radii', 'falloff']);
  if (!o.has('center') || !o.has('radii')) refuse(path, 'needs center and radii');
  const center = numbers(o.get('center'), `${path}.center`, 3);
  const radii = numbers(o.get('radii'), `${path}.radii`, 3);
  for (const r of radii) if (!(r > 0)) refuse(`${path}.radii`, 'must be > 0');
  const falloff = o.has('falloff') ? numberIn(o.get('falloff'), `${path}.falloff`, 0, 100, '0..100') : f32(0.2);
  return { center, radii, falloff };
}

function parseObject(j: Json, path: string): NamedView['objects'][number] {
  const o = onlyKeys(j, path, ['name', 'visible', 'cutaway', 'opacity', 'render_scale', 'ambient', 'diffuse',
    'silhouette_rgb', 'silhouette_strength']);
  const n = o.get('name');
  if (!n || n.t !== 'str' || n.v.length === 0) refuse(`${path}.name`, 'must be a non-empty string');
  const out: NamedView['objects'][number] = { name: n.v };
  if (encoder.encode(n.v).length >= 48) refuse(`${path}.name`, 'an object name has at most 47 bytes');
  if (o.has('visible')) out.visible = boolean(o.get('visible'), `${path}.visible`);
  if (o.has('cutaway')) out.cutaway = boolean(o.get('cutaway'), `${path}.cutaway`);
  if (o.has('opacity')) out.opacity = numberIn(o.get('opacity'), `${path}.opacity`, 0, 1024, '0..1024');
  if (o.has('render_scale')) out.renderScale = numberIn(o.get('render_scale'), `${path}.render_scale`, 1 / 64, 4096, '1/64..4096');
  if (o.has('ambient')) out.ambient = numberIn(o.get('ambient'), `${path}.ambient`, 0, 16, '0..16');
  if (o.has('diffuse')) out.diffuse = numberIn(o.get('diffuse'), `${path}.diffuse`, 0, 16, '0..16');
  if (o.has('silhouette_rgb')) {
    out.silhouetteRgb = unitNumbers(o.get('silhouette_rgb'), `${path}.silhouette_rgb`, 3);
  }
  if (o.has('silhouette_strength'))
    out.silhouetteStrength = numberIn(o.get('silhouette_strength'), `${path}.silhouette_strength`, 0, 1, '0..1');
  return out;
}

// n numbers, each 0..1 (colours).
function unitNumbers(j: Json | undefined, path: string, n: number): number[] {
  const xs = numbers(j, path, n);
  for (const c of xs) if (!(c >= 0 && c <= 1)) refuse(path, 'must be 0..1');
  return xs;
}

function parseNamed(j: Json, path: string): NamedView {
  const o = onlyKeys(j, path, ['name', 'mode', 'camera', 'orbit', 'plane', 'slice', 'clip_planes', 'ellipsoid', 'objects',
    'light', 'background', 'sample_distance']);
  const n = o.get('name');
  if (!n || n.t !== 'str') refuse(`${path}.name`, 'must be a string');
  const problem = nameProblem(n.v);
  if (problem) refuse(`${path}.name`, problem);
  const m = o.get('mode');
  if (!m || m.t !== 'str') refuse(`${path}.mode`, 'must be "slice" or "volume"');
  if (m.v !== 'slice' && m.v !== 'volume') refuse(`${path}.mode`, `must be "slice" or "volume", not "${m.v}"`);
  const v: NamedView = { name: n.v, mode: m.v, clipPlanes: [], objects: [] };
  if (o.has('camera') && o.has('orbit')) refuse(path, 'has both camera and orbit; give one');
  if (o.has('camera')) v.camera = parseCamera(o.get('camera')!, `${path}.camera`);
  if (o.has('orbit')) v.orbit = parseOrbit(o.get('orbit')!, `${path}.orbit`);
  if (o.has('plane')) v.plane = parsePlane(o.get('plane'), `${path}.plane`);
  if (o.has('slice')) v.slice = parseSlice(o.get('slice')!, `${path}.slice`);
  if (o.has('clip_planes')) {
    const c = o.get('clip_planes')!;
    if (c.t !== 'arr' || c.v.length > 4) refuse(`${path}.clip_planes`, 'must be an array of at most 4 planes');
    c.v.forEach((p, i) => v.clipPlanes.push(parsePlane(p, `${path}.clip_planes[${i}]`)));
  }
  if (o.has('ellipsoid')) v.ellipsoid = parseEllipsoid(o.get('ellipsoid')!, `${path}.ellipsoid`);
  if (o.has('objects')) {
    const list = o.get('objects')!;
    if (list.t !== 'arr' || list.v.length > MAX_OBJECTS) refuse(`${path}.objects`, 'must be an array of at most 255 objects');
    const seen = new Set<string>();
    list.v.forEach((x, i) => {
      const at = `${path}.objects[${i}]`;
      const ob = parseObject(x, at);
      v.objects.push(ob);
      if (seen.has(ob.name)) refuse(`${at}.name`, `names object '${ob.name}' twice`);
      seen.add(ob.name);
    });
  }
  if (o.has('light')) {
    const l = onlyKeys(o.get('light')!, `${path}.light`, ['direction', 'view_relative']);
    if (!l.has('direction')) refuse(`${path}.light`, 'needs direction');
    const direction = nonzero3(l.get('direction'), `${path}.light.direction`);
    const viewRelative = l.has('view_relative') ? boolean(l.get('view_relative'), `${path}.light.view_relative`) : true;
    v.light = { direction, viewRelative };
  }
  if (o.has('background')) {
    v.background = unitNumbers(o.get('background'), `${path}.background`, 4);
  }
  if (o.has('sample_distance'))
    v.sampleDistance = numberIn(o.get('sample_distance'), `${path}.sample_distance`, 0.05, 8, '0.05..8 voxels');
  return v;
}

/** parse_views(): the schema of a VIEW payload (UTF-8 JSON text). `where` prefixes the paths. */
export function parseViews(text: string, where = 'VIEW'): NamedView[] {
  let j: Json;
  try {
    j = parseJson(text);
  } catch (e) {
    if (e instanceof JsonSyntaxError) refuse(where, `not valid JSON: ${e.message}`);
    throw e;
  }
  const top = onlyKeys(j, where, ['version', 'views']);
  const version = top.get('version');
  if (!version || version.t !== 'num' || !version.int) refuse(`${where}.version`, 'must be an integer');
  if (BigInt.asIntN(64, BigInt(version.text)) !== BigInt(VIEW_SCHEMA_VERSION))
    refuse(`${where}.version`, `is ${dumpJson(version)}; this reader knows version 1`, 'unsupported_version');
  const views: NamedView[] = [];
  const list = top.get('views');
  if (!list) return views;
  if (list.t !== 'arr' || list.v.length > MAX_VIEWS) refuse(`${where}.views`, 'must be an array of at most 1024 views');
  list.v.forEach((x, i) => {
    const at = `${where}.views[${i}]`;
    const v = parseNamed(x, at);
    if (views.some((w) => w.name === v.name)) refuse(`${at}.name`, `'${v.name}' is the name of an earlier view`);
    views.push(v);
  });
  return views;
}

export type ViewsResult =
  | { kind: 'none' }
  | { kind: 'views'; views: NamedView[] }
  | { kind: 'error'; code: PackError['code']; message: string };

/** read_views(): the outcome without throwing; a newer schema version is an unsupported_version error. */
export function readViewsResult(p: Pack): ViewsResult {
  const e = p.find('VIEW');
  if (!e) return { kind: 'none' };
  try {
    if (e.rawSize > MAX_VIEW_SECTION_BYTES)
      return { kind: 'error', code: 'corrupt', message: `VIEW: ${e.rawSizeBig} bytes, more than the 4 MiB a VIEW may hold` };
    const bytes = p.decode(e, { verify: true });
    let text: string;
    try {
      text = new TextDecoder('utf-8', { fatal: true }).decode(bytes); // strips a BOM, as nlohmann-json skips it
    } catch {
      return { kind: 'error', code: 'corrupt', message: 'VIEW: not valid JSON: invalid UTF-8' };
    }
    return { kind: 'views', views: parseViews(text, 'VIEW') };
  } catch (err) {
    if (err instanceof SchemaError) return { kind: 'error', code: err.code, message: err.message };
    if (err instanceof PackError) return { kind: 'error', code: err.code, message: err.message };
    throw err;
  }
}

/**
 * The pack's named views; null without a VIEW section or when its schema version is not 1 (a
 * newer schema: ignored, SPEC.md). Throws PackError('corrupt') naming VIEW and the JSON path when
 * the section breaks the schema (and the decode error, e.g. checksum_mismatch, when it is damaged).
 */
export function readViews(p: Pack): NamedView[] | null {
  const r = readViewsResult(p);
  if (r.kind === 'none') return null;
  if (r.kind === 'views') return r.views;
  if (r.code === 'unsupported_version') return null;
  throw new PackError(r.code, r.message);
}
