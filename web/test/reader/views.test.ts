// The VIEW schema (SPEC.md "VIEW") on hand-made packs: what readViews returns or refuses, and the
// same views / views_error that limner-play info --json gives for the same bytes.
import { describe, expect, it } from 'vitest';
import { Pack, PackError, packInfo, readViews } from '../../src/pack';
import { makePack, utf8, zstdRawFrame } from './make_pack';
import { cppInfoMany, tempDir, writeTemp } from './helpers';

const viewPack = (json: string, zstd = false) => {
  const raw = utf8(json);
  return makePack([{ kind: 'VIEW', elementType: 0, rank: 1, dims: [raw.length], codec: zstd ? 1 : 0,
    payload: zstd ? zstdRawFrame(raw) : raw, rawSize: raw.length }]);
};

const EXAMPLE = `{"version": 1, "views": [
  {"name": "left hemisphere cut away", "mode": "volume",
   "camera": {"eye": [310.5, 120.2, 160.0], "target": [96, 114, 70], "up": [0, 0, 1], "fov": 30},
   "plane": {"point": [96, 114, 70], "normal": [0, 0, 1]},
   "slice": {"pan": [0, 0], "zoom": 1, "rotation": 0},
   "clip_planes": [{"point": [96, 114, 70], "normal": [-1, 0, 0]}],
   "ellipsoid": {"center": [96, 114, 70], "radii": [40, 40, 40], "falloff": 0.2},
   "objects": [{"name": "skull", "visible": false}, {"name": "cortex", "opacity": 0.6, "ambient": 0.5}],
   "light": {"direction": [-0.4, 0.6, 1], "view_relative": true},
   "background": [1, 1, 1, 1], "sample_distance": 0.5}]}`;

const view = (fields: string, name = 'a') => `{"version": 1, "views": [{"name": "${name}", "mode": "slice"${fields}}]}`;

// JSON text -> the message readViews refuses it with (null: accepted).
const REFUSED: [string, string | null][] = [
  [EXAMPLE, null],
  ['{"version": 1}', null],
  ['{"version": 1, "views": []}', null],
  [view(', "orbit": {"yaw": -400}'), null],
  ['{"version": 1, "views": [], "extra": 1}', 'VIEW.extra: unknown key'],
  ['{"views": [], "version": 1, "b": 0, "a": 0}', 'VIEW.a: unknown key'],
  ['{"version": 1.0, "views": []}', 'VIEW.version: must be an integer'],
  ['{"version": "1", "views": []}', 'VIEW.version: must be an integer'],
  ['[1]', 'VIEW: must be an object'],
  ['{"version": 1, "views": {}}', 'VIEW.views: must be an array of at most 1024 views'],
  [view(', "colour": 1'), 'VIEW.views[0].colour: unknown key'],
  [view(', "camera": {"eye": [1, 2], "target": [0, 0, 0]}'), 'VIEW.views[0].camera.eye: must be an array of 3 numbers'],
  [view(', "camera": {"eye": [1, 2, "x"], "target": [0, 0, 0]}'), 'VIEW.views[0].camera.eye[2]: must be a number'],
  [view(', "camera": {"eye": [1, 2, 3], "target": [1, 2, 3]}'), 'VIEW.views[0].camera: eye and target coincide'],
  [view(', "camera": {"eye": [1, 2, 3]}'), 'VIEW.views[0].camera: needs eye and target'],
  [view(', "camera": {"eye": [1, 2, 3], "target": [0, 0, 0], "fov": 180}'), 'VIEW.views[0].camera.fov: must be 1..179 degrees'],
  [view(', "camera": {"eye": [1, 2, 3], "target": [0, 0, 0], "up": [0, 0, 0]}'), 'VIEW.views[0].camera.up: must not be the zero vector'],
  [view(', "camera": {"eye": [1, 2, 3], "target": [0, 0, 0], "zoom": 1}'), 'VIEW.views[0].camera.zoom: unknown key'],
  [view(', "camera": {"eye": [1, 2, 3], "target": [0, 0, 0]}, "orbit": {}'), 'VIEW.views[0]: has both camera and orbit; give one'],
  [view(', "orbit": {"pitch": 90}'), 'VIEW.views[0].orbit.pitch: must be -89..89 degrees'],
  [view(', "orbit": {"distance": 0.001}'), 'VIEW.views[0].orbit.distance: must be 0.01..100'],
  [view(', "slice": {"zoom": 0}'), 'VIEW.views[0].slice.zoom: must be 0.001..1000'],
  [view(', "plane": {"point": [0, 0, 0]}'), 'VIEW.views[0].plane: needs point and normal'],
  [view(', "clip_planes": [{}, {}, {}, {}, {}]'), 'VIEW.views[0].clip_planes: must be an array of at most 4 planes'],
  [view(', "clip_planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}, {"point": [0, 0, 0], "normal": [1e-30, 0, 0]}]'), 'VIEW.views[0].clip_planes[1].normal: must not be the zero vector'],
  [view(', "ellipsoid": {"center": [0, 0, 0], "radii": [1, 0, 1]}'), 'VIEW.views[0].ellipsoid.radii: must be > 0'],
  [view(', "objects": [{"name": "x"}, {"name": "x"}]'), "VIEW.views[0].objects[1].name: names object 'x' twice"],
  [view(', "objects": [{"name": ""}]'), 'VIEW.views[0].objects[0].name: must be a non-empty string'],
  [view(`, "objects": [{"name": "${'o'.repeat(48)}"}]`), 'VIEW.views[0].objects[0].name: an object name has at most 47 bytes'],
  [view(', "objects": [{"name": "x", "opacity": 2000}]'), 'VIEW.views[0].objects[0].opacity: must be 0..1024'],
  [view(', "objects": [{"name": "x", "silhouette_rgb": [0, 2, 0]}]'), 'VIEW.views[0].objects[0].silhouette_rgb: must be 0..1'],
  [view(', "objects": [{"name": "x", "visible": 1}]'), 'VIEW.views[0].objects[0].visible: must be true or false'],
  [view(', "light": {"view_relative": false}'), 'VIEW.views[0].light: needs direction'],
  [view(', "background": [0, 0, 0]'), 'VIEW.views[0].background: must be an array of 4 numbers'],
  [view(', "sample_distance": 0.01'), 'VIEW.views[0].sample_distance: must be 0.05..8 voxels'],
  [view(', "sample_distance": 1e39'), null], // refused as invalid JSON: checked below by prefix
  [view('', ''), 'VIEW.views[0].name: a view name must not be empty'],
  [view('', 'n'.repeat(64)), `VIEW.views[0].name: a view name has at most 63 bytes, '${'n'.repeat(64)}' has 64`],
  [view('', 'tab\\there'), 'VIEW.views[0].name: a view name must not contain control characters'],
  ['{"version": 1, "views": [{"name": "a", "mode": "slice"}, {"name": "a", "mode": "volume"}]}', "VIEW.views[1].name: 'a' is the name of an earlier view"],
  ['{"version": 1, "views": [{"name": "a", "mode": "3d"}]}', 'VIEW.views[0].mode: must be "slice" or "volume", not "3d"'],
  ['{"version": 1, "views": [{"name": "a"}]}', 'VIEW.views[0].mode: must be "slice" or "volume"'],
  ['{"version": 1, "views": [', null], // invalid JSON
];

async function refusal(p: Pack): Promise<string | null> {
  try {
    readViews(p);
    return null;
  } catch (e) {
    if (!(e instanceof PackError)) throw e;
    expect(e.code).toBe('corrupt');
    return e.message;
  }
}

describe('VIEW schema', () => {
  const dir = tempDir();
  const packs: { path: string; bytes: Uint8Array }[] = [];

  it('reads the example of SPEC.md with its values and the defaults', async () => {
    const p = await Pack.open(await viewPack(EXAMPLE, true));
    const [v] = readViews(p)!;
    expect(v!.name).toBe('left hemisphere cut away');
    expect(v!.mode).toBe('volume');
    expect(v!.camera).toEqual({ eye: [Math.fround(310.5), Math.fround(120.2), 160], target: [96, 114, 70], up: [0, 0, 1], fov: 30 });
    expect(v!.clipPlanes).toEqual([{ point: [96, 114, 70], normal: [-1, 0, 0] }]);
    expect(v!.objects).toEqual([{ name: 'skull', visible: false }, { name: 'cortex', opacity: Math.fround(0.6), ambient: 0.5 }]);
    expect(v!.light).toEqual({ direction: [Math.fround(-0.4), Math.fround(0.6), 1], viewRelative: true });
    expect(v!.sampleDistance).toBe(0.5);
    const [o] = readViews(await Pack.open(await viewPack(view(', "orbit": {}, "slice": {}, "ellipsoid": {"center": [0,0,0], "radii": [1,1,1]}'))))!;
    expect(o!.orbit).toEqual({ yaw: 60, pitch: 25, distance: 1 });
    expect(o!.slice).toEqual({ pan: [0, 0], zoom: 1, rotation: 0 });
    expect(o!.ellipsoid!.falloff).toBe(Math.fround(0.2));
  });

  it.each(REFUSED.map(([json, msg], i) => [i, json, msg] as const))('case %i', async (i, json, msg) => {
    const bytes = await viewPack(json);
    packs.push({ path: writeTemp(dir, `view-${i}.limner`, bytes), bytes });
    const got = await refusal(await Pack.open(bytes));
    if (json.includes('1e39') || json.endsWith('[')) expect(got).toMatch(/^VIEW: not valid JSON: /);
    else expect(got).toBe(msg);
  });

  it('another schema version is ignored (null), no VIEW is null, a VIEW over 4 MiB is refused', async () => {
    const v2 = await viewPack('{"version": 2, "views": [{"anything": true}]}');
    packs.push({ path: writeTemp(dir, 'view-v2.limner', v2), bytes: v2 });
    const p = await Pack.open(v2);
    expect(readViews(p)).toBeNull();
    expect((packInfo(p) as Record<string, unknown>).views_error).toBe('VIEW.version: is 2; this reader knows version 1');
    expect(readViews(await Pack.open(await makePack([])))).toBeNull();
    const big = utf8(`{"version": 1, "views": [], "pad": "${' '.repeat(4 << 20)}"}`);
    const huge = await makePack([{ kind: 'VIEW', elementType: 0, rank: 1, dims: [big.length], payload: big }]);
    expect(await refusal(await Pack.open(huge))).toBe(`VIEW: ${big.length} bytes, more than the 4 MiB a VIEW may hold`);
  });

  it('a damaged VIEW payload is its checksum_mismatch', async () => {
    const b = await viewPack(EXAMPLE);
    b[200] ^= 1;
    const p = await Pack.open(b);
    expect(() => readViews(p)).toThrow(expect.objectContaining({ code: 'checksum_mismatch' }));
  });

  it('packInfo of every pack above equals limner-play info --json (views, views_error)', async () => {
    expect(packs.length).toBeGreaterThan(REFUSED.length);
    const cpp = cppInfoMany(packs.map((x) => x.path));
    for (const [i, { path, bytes }] of packs.entries()) {
      const mine = packInfo(await Pack.open(bytes, path)) as Record<string, unknown>;
      const c = cpp[i]!;
      if (typeof c.views_error === 'string' && c.views_error.includes('not valid JSON')) {
        // nlohmann-json words its syntax errors its own way: compare the category only.
        expect(mine.views_error, path).toMatch(/^VIEW: not valid JSON: /);
        mine.views_error = c.views_error;
      } else if (typeof c.views_error === 'string' && c.views_error.includes('number overflow')) {
        expect(mine.views_error, path).toMatch(/^VIEW: not valid JSON: number overflow/);
        mine.views_error = c.views_error;
      }
      expect(mine, path).toEqual(c);
    }
  });
});
