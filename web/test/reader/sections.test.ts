// Section views on hand-made packs whose checksums hold: OBJS, ATLS, TILE, OTFN (compared with
// limner-play info --json, which reads them through the C++ views), BRCK, LABL, BNDY and zstd frames.
import { describe, expect, it } from 'vitest';
import { Pack, PackError, lookupAxisScale, packInfo, readBoundary, readBricks, readLabels, readObjects, readTiling, readVolume, checkVolumeValues } from '../../src/pack';
import * as C from '../../src/pack/contract';
import { makePack, utf8, zstdRawFrame, type SectionSpec } from './make_pack';
import { cppInfoMany, tempDir, writeTemp } from './helpers';

function record(o: { label?: number; flags?: number; name?: string | Uint8Array; floats?: Record<number, number>; u32?: Record<number, number> }, size = 160): Uint8Array {
  const r = new Uint8Array(size);
  const dv = new DataView(r.buffer);
  dv.setUint32(0, o.label ?? 1, true);
  dv.setUint32(4, o.flags ?? 1, true);
  r.set(typeof o.name === 'string' || o.name === undefined ? utf8(o.name ?? 'obj') : o.name, 8);
  for (const [at, v] of Object.entries(o.floats ?? {})) dv.setFloat32(Number(at), v, true);
  for (const [at, v] of Object.entries(o.u32 ?? {})) dv.setUint32(Number(at), v, true);
  return r;
}
const concat = (parts: Uint8Array[]) => {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) out.set(p, at), (at += p.length);
  return out;
};
const objs = (records: Uint8Array[], count = records.length): SectionSpec => ({
  kind: 'OBJS', elementType: 7, rank: 1, dims: [count], payload: concat(records),
});

async function error(f: () => unknown): Promise<PackError> {
  try {
    await f();
  } catch (e) {
    if (e instanceof PackError) return e;
    throw e;
  }
  throw new Error('no error');
}

const OBJS_CASES: [string, SectionSpec[], string | null][] = [
  ['two records', [objs([record({ label: 1, name: 'a' }), record({ label: 2, name: 'b', flags: 5, floats: { 64: 2 }, u32: { 100: 1 } })])], null],
  ['176-byte records, first 160 read', [objs([record({ name: 'a' }, 176), record({ label: 9, name: 'b' }, 176)])], null],
  ['label 0', [objs([record({ label: 0 })])], 'OBJS section (data at byte 128): object 0 (payload byte 0) "obj": label (record byte 0) is 0, the background'],
  ['by value range may share labels', [objs([record({ label: 0, flags: 3 }), record({ label: 0, flags: 3 })])], null],
  ['duplicate label', [objs([record({ label: 4, name: 'a' }), record({ label: 4, name: 'b' })])], 'OBJS section (data at byte 128): object 1 (payload byte 160) "b": label 4 is also object 0\'s'],
  ['name without NUL', [objs([record({ name: new Uint8Array(48).fill(65) })])], 'OBJS section (data at byte 128): object 0 (payload byte 0): name (record byte 8) is not NUL-terminated'],
  ['NaN opacity', [objs([record({ floats: { 76: NaN } })])], 'OBJS section (data at byte 128): object 0 (payload byte 0) "obj": opacity is not finite'],
  ['cubes without a scale', [objs([record({ flags: 5, u32: { 100: 1 } })])], 'OBJS section (data at byte 128): object 0 (payload byte 0) "obj": has cubes but render_scale (record byte 64) or cube_size (record byte 100) is not positive'],
  ['256 objects', [objs(Array.from({ length: 256 }, (_, i) => record({ label: i + 1 })))], 'OBJS section (data at byte 128): dims[0] (entry byte 48): 256 objects, more than the 255 a pack may hold (pack::kMaxObjects: label textures hold an object index + 1 in 8 bits)'],
  ['no records', [{ kind: 'OBJS', elementType: 7, rank: 1, dims: [0], payload: new Uint8Array(0) }], 'OBJS section (data at byte 128): dims[0] (entry byte 48) is 0: a pack with OBJS holds 1..255 objects'],
  ['atlas set out of range', [
    objs([record({ flags: 5, floats: { 64: 1 }, u32: { 96: 1, 100: 1 } })]),
    { kind: 'ATLS', elementType: 1, channels: 4, rank: 3, dims: [4, 4, 1], params: [1, 1, 2, 1, 0], payload: new Uint8Array(64) },
  ], null],
  ['tiling faces that do not match', [
    { kind: 'TILE', elementType: 1, rank: 3, dims: [2, 1, 1], params: [0, 0, 2, 7], payload: new Uint8Array([1, 0]) },
  ], null],
  ['tiling cube out of range', [
    { kind: 'TILE', elementType: 1, rank: 3, dims: [2, 1, 1], params: [0, 0, 2, 7], payload: new Uint8Array([16, 0]) },
  ], null],
  ['a good tiling and an atlas of 256 sets', [
    { kind: 'TILE', elementType: 1, rank: 3, dims: [2, 1, 1], params: [0, 0, 2, 7], payload: new Uint8Array([1, 2]) },
    { kind: 'ATLS', elementType: 1, channels: 4, rank: 3, dims: [4, 4, 256], params: [1, 256, 2, 1, 0], payload: new Uint8Array(16 * 256 * 4) },
  ], null],
];

describe('OBJS, ATLS, TILE views', () => {
  it.each(OBJS_CASES.map(([name, s, msg]) => [name, s, msg] as const))('%s', async (_name, sections, msg) => {
    const p = await Pack.open(await makePack(sections));
    if (!p.find('OBJS')) return;
    if (msg === null) expect(readObjects(p)!.length).toBe(p.find('OBJS')!.dims[0]);
    else expect((await error(() => readObjects(p))).message).toBe(msg);
  });

  it('a 176-byte record stride reads the first 160 bytes of each record', async () => {
    const o = readObjects(await Pack.open(await makePack(OBJS_CASES[1]![1])))!;
    expect(o.map((r) => [r.label, r.name])).toEqual([[1, 'a'], [9, 'b']]);
  });

  it('packInfo equals limner-play info --json for every pack above (objects, atlas, tiling and their errors)', async () => {
    const dir = tempDir();
    const packs = await Promise.all(OBJS_CASES.map(([, s]) => makePack(s)));
    const paths = packs.map((b, i) => writeTemp(dir, `objs-${i}.limner`, b));
    const cpp = cppInfoMany(paths);
    for (const [i, b] of packs.entries()) expect(packInfo(await Pack.open(b, paths[i])), OBJS_CASES[i]![0]).toEqual(cpp[i]);
  });
});

describe('the metric lookup (TILE params[5] = 1, feature bit 4)', () => {
  const metric: SectionSpec = { kind: 'TILE', elementType: 1, rank: 3, dims: [2, 1, 1], params: [0, 0, 2, 7, 0, 1], payload: new Uint8Array([1, 2]) };
  const withBit = BigInt(C.kFeatureMetricLookup);

  it('reads as metric where the header requires the feature, as limner-play info does', async () => {
    const b = await makePack([metric], { requiredFeatures: withBit });
    const dir = tempDir();
    const file = writeTemp(dir, 'metric.limner', b);
    const p = await Pack.open(b, file);
    expect(readTiling(p, null)!.metric).toBe(true);
    const [cpp] = cppInfoMany([file]);
    expect(packInfo(p)).toEqual(cpp);
    expect((packInfo(p) as { tiling: { metric_lookup: boolean } }).tiling.metric_lookup).toBe(true);
  });

  it('is corrupt without the feature bit, and a space other than 0 or 1 is refused', async () => {
    const e = await error(async () => Pack.open(await makePack([metric], { requiredFeatures: 0n })));
    expect(e.message).toContain('has a metric lookup but the header does not require the metric-lookup feature');
    const bad = { ...metric, params: [0, 0, 2, 7, 0, 2] };
    const f = await error(async () => Pack.open(await makePack([bad], { requiredFeatures: withBit })));
    expect(f.message).toContain('TILE lookup space (params[5]) must be 0 (voxels) or 1 (metric), is 2');
  });

  it('scales each axis by its spacing over the mean edge, and only in metric space', () => {
    const a = lookupAxisScale(true, [0.5, 1, 2]);
    [0.5, 1, 2].forEach((v, i) => expect(a[i]).toBeCloseTo(v, 12));
    expect(lookupAxisScale(false, [0.5, 1, 2])).toEqual([1, 1, 1]);
  });
});

describe('the volume offset (SVOL params[0], feature bit 5)', () => {
  const svol = (params: number[]): SectionSpec => ({
    kind: 'SVOL', elementType: 2, rank: 3, dims: [3, 1, 1], valueRange: [-1024, -1022], params,
    payload: new Uint8Array(new Uint16Array([0, 1, 2]).buffer),
  });
  const bit = BigInt(C.kFeatureVolumeOffset);

  it('adds the offset to every stored voxel, as limner-play info does', async () => {
    const b = await makePack([svol([(-1024) >>> 0])], { requiredFeatures: bit });
    const dir = tempDir();
    const file = writeTemp(dir, 'offset.limner', b);
    const p = await Pack.open(b, file);
    const v = readVolume(p);
    expect(v.valueOffset).toBe(-1024);
    expect(() => checkVolumeValues(p, v)).not.toThrow();  // -1024..-1022 lie in value_range
    const [cpp] = cppInfoMany([file]);
    expect(packInfo(p)).toEqual(cpp);
  });

  it('is corrupt without the feature bit, and refused on f32', async () => {
    const e = await error(async () => Pack.open(await makePack([svol([(-1024) >>> 0])], { requiredFeatures: 0n })));
    expect(e.message).toContain('has a value offset but the header does not require the volume-offset feature');
    const f32: SectionSpec = { ...svol([5]), elementType: 6, payload: new Uint8Array(new Float32Array([0, 1, 2]).buffer) };
    const f = await error(async () => Pack.open(await makePack([f32], { requiredFeatures: bit })));
    expect(f.message).toContain('SVOL value offset (params[0]) must be 0 for f32, is 5');
  });
});

describe('derived gradients (SVOL params[1], feature bit 6)', () => {
  const svol = (params: number[]): SectionSpec => ({
    kind: 'SVOL', elementType: 1, rank: 3, dims: [3, 1, 1], valueRange: [0, 2], params, payload: new Uint8Array([0, 1, 2]),
  });
  const bit = BigInt(C.kFeatureDerivedGradients);

  it('is read as the volume view says, and named as limner-play info names it', async () => {
    const b = await makePack([svol([0, C.kGradientsDerived])], { requiredFeatures: bit });
    const file = writeTemp(tempDir(), 'derived.limner', b);
    const p = await Pack.open(b, file);
    expect(readVolume(p).gradientsDerived).toBe(true);
    const [cpp] = cppInfoMany([file]);
    expect(packInfo(p)).toEqual(cpp);
    expect(JSON.stringify(packInfo(p))).toContain('derived-gradients');
  });

  it('is corrupt without the feature bit, and params[1] above 1 is refused', async () => {
    const e = await error(async () => Pack.open(await makePack([svol([0, 1])], { requiredFeatures: 0n })));
    expect(e.message).toContain('derives its gradients but the header does not require the derived-gradients feature');
    const f = await error(async () => Pack.open(await makePack([svol([0, 2])], { requiredFeatures: bit })));
    expect(f.message).toContain('SVOL gradients (params[1]) must be 0 (GRAD section) or 1 (derived), is 2');
  });
});

// A 4x4x4 u8 volume, a MASK stand-in, LABL, and BRCK with brick size 2 (2x2x2 bricks).
function gpuPack(brck: { payload: Uint8Array; entries: number }, opts: { labl?: boolean; bndy?: Uint8Array } = {}): Promise<Uint8Array> {
  const sections: SectionSpec[] = [
    { kind: 'SVOL', elementType: 1, rank: 3, dims: [4, 4, 4], valueRange: [0, 255], payload: new Uint8Array(64).fill(7) },
    objs([record({ label: 1, name: 'a' }), record({ label: 2, name: 'b' })]),
    { kind: 'BRCK', elementType: 0, rank: 3, dims: [2, 2, 2], params: [2, brck.entries], payload: brck.payload },
  ];
  if (opts.labl !== false) {
    sections.push({ kind: 'MASK', elementType: 0, rank: 3, dims: [4, 4, 4], payload: utf8('vdb') });
    sections.push({ kind: 'LABL', elementType: 1, rank: 3, dims: [4, 4, 4], valueRange: [0, 2], payload: new Uint8Array(64).fill(1) });
  }
  if (opts.bndy)
    sections.push({ kind: 'BNDY', elementType: 1, channels: 2, rank: 3, dims: [4, 4, 4], valueRange: [0, 2], payload: opts.bndy });
  return makePack(sections);
}
function bricks(offsets: number[], objects: number[], ranges?: number[]): { payload: Uint8Array; entries: number } {
  const count = 8;
  const b = new Uint8Array(8 * count + 4 + objects.length);
  const dv = new DataView(b.buffer);
  for (let i = 0; i < count; ++i) dv.setUint16(4 * i, ranges?.[2 * i] ?? 100, true), dv.setUint16(4 * i + 2, ranges?.[2 * i + 1] ?? 200, true);
  offsets.forEach((o, i) => dv.setUint32(4 * count + 4 * i, o, true));
  b.set(objects, 8 * count + 4);
  return { payload: b, entries: objects.length };
}

describe('BRCK, LABL, BNDY views', () => {
  const dims: [number, number, number] = [4, 4, 4];
  const cases: [string, { payload: Uint8Array; entries: number }, string | null][] = [
    ['good', bricks([0, 1, 2, 2, 2, 2, 2, 2, 3], [1, 2, 1, 2].slice(0, 3)), null],
    ['offsets start at 1', bricks([1, 1, 2, 2, 2, 2, 2, 2, 3], [1, 2, 1]), 'BRCK section: offsets must start at 0 and end at params[1] = 3 (byte 32)'],
    ['offsets decrease', bricks([0, 2, 1, 2, 2, 2, 2, 2, 3], [1, 2, 1]), 'BRCK section: offset 2 (byte 40) decreases or passes the end'],
    ['object 0', bricks([0, 1, 1, 1, 1, 1, 1, 1, 1], [0]), 'BRCK section: object entry 0 (byte 68) is 0: objects are 1..2, strictly ascending per brick'],
    ['object beyond OBJS', bricks([0, 1, 1, 1, 1, 1, 1, 1, 1], [3]), 'BRCK section: object entry 0 (byte 68) is 3: objects are 1..2, strictly ascending per brick'],
    ['not ascending', bricks([0, 2, 2, 2, 2, 2, 2, 2, 2], [2, 1]), 'BRCK section: object entry 1 (byte 69) is 1: objects are 1..2, strictly ascending per brick'],
    ['min > max', bricks([0, 0, 0, 0, 0, 0, 0, 0, 0], [], [5, 4]), 'BRCK section: brick 0 (byte 0): min > max'],
  ];
  it.each(cases)('%s', async (_name, b, msg) => {
    const p = await Pack.open(await gpuPack(b));
    if (msg === null) {
      const v = readBricks(p, dims, 2)!;
      expect([v.brick, v.dims, Array.from(v.offsets), Array.from(v.objects)]).toEqual([2, [2, 2, 2], [0, 1, 2, 2, 2, 2, 2, 2, 3], [1, 2, 1]]);
      expect(v.ranges.length).toBe(16);
      expect(readLabels(p, dims, 2)!.length).toBe(64);
    } else expect((await error(() => readBricks(p, dims, 2))).message).toBe(msg);
  });

  it('bricks naming objects need LABL; LABL needs MASK; a raw_size that is not 8 x bricks + 4 + E is refused at open', async () => {
    const p = await Pack.open(await gpuPack(cases[0]![1], { labl: false }));
    expect((await error(() => readBricks(p, dims, 2))).message).toBe('BRCK section: lists objects but the pack has no LABL');
    const bad = await gpuPack({ payload: new Uint8Array(70), entries: 3 });
    expect((await error(() => Pack.open(bad))).message).toMatch(/BRCK raw_size 70 is not 8 x bricks \+ 4 \+ entries \(params\[1\]\)$/);
    const labelsOnly = await makePack([{ kind: 'LABL', elementType: 1, rank: 3, dims: [4, 4, 4], payload: new Uint8Array(64) }]);
    expect((await error(async () => readLabels(await Pack.open(labelsOnly), dims, 2))).message).toContain('LABL must exist exactly when MASK does');
    const p2 = await Pack.open(await gpuPack(cases[0]![1]));
    expect((await error(() => readLabels(p2, dims, 0))).message).toBe('LABL section: byte 0 names object 1 of 0');
    expect((await error(() => readLabels(p2, [4, 4, 5], 2))).message).toBe('LABL section: dims 4x4x4 differ from the SVOL dims 4x4x5');
  });

  it('BNDY: margins 1..127, objects <= value_range max <= the OBJS count', async () => {
    const good = new Uint8Array(128);
    for (let i = 0; i < 64; ++i) good[2 * i] = 1, (good[2 * i + 1] = 5);
    const p = await Pack.open(await gpuPack(cases[0]![1], { bndy: good }));
    expect(readBoundary(p, dims, 2)!.length).toBe(128);
    expect((await error(() => readBoundary(p, dims, 1))).message).toMatch(/^BNDY section \(data at byte \d+\): BNDY names object 2 but OBJS holds 1 objects/);
    const zero = good.slice();
    zero[7] = 0x80;
    const pz = await Pack.open(await gpuPack(cases[0]![1], { bndy: zero }));
    expect((await error(() => readBoundary(pz, dims, 2))).message).toMatch(/voxel 3 \(payload byte 6\): margin is 0 \(must be 1\.\.127\)$/);
  });
});

describe('zstd sections', () => {
  const svol = (payload: Uint8Array, rawSize = 64): SectionSpec => ({
    kind: 'SVOL', codec: 1, elementType: 1, rank: 3, dims: [4, 4, 4], valueRange: [0, 255], payload, rawSize,
  });
  const data = Uint8Array.from({ length: 64 }, (_, i) => i);
  const frame = zstdRawFrame(data, { checksum: true });

  it('a frame of raw blocks decodes to raw_size', async () => {
    const p = await Pack.open(await makePack([svol(frame)]));
    expect(Array.from(readVolume(p).data)).toEqual(Array.from(data));
  });

  it.each([
    ['content size differs', zstdRawFrame(data, { contentSize: 65 }), 'zstd frame holds 65 bytes but raw_size is 64'],
    ['no content size', zstdRawFrame(data, { contentSize: null }), 'zstd frame does not record its content size'],
    ['two frames', concat([zstdRawFrame(data.subarray(0, 32), { contentSize: 64 }), zstdRawFrame(data.subarray(32))]), 'stored bytes are not exactly one zstd frame'],
    ['blocks too short for the content size', zstdRawFrame(data.subarray(0, 32), { contentSize: 64 }), 'zstd blocks cannot produce raw_size 64'],
    ['a trailing byte', concat([frame, new Uint8Array(1)]), 'stored bytes are not exactly one zstd frame'],
    ['cut short', frame.subarray(0, 40), 'stored bytes are not exactly one zstd frame'],
    ['not zstd', data, 'stored bytes are not a zstd frame'],
  ])('%s is corrupt', async (_name, stored, why) => {
    const p = await Pack.open(await makePack([svol(stored)]));
    const e = await error(() => p.decode(p.entries[0]!));
    expect(e.code).toBe('corrupt');
    expect(e.message).toBe(`section 0 (SVOL id 0, table entry at byte ${p.tableOffset}, data at byte 128): ${why}`);
  });

  it('an absurd raw_size is refused before allocating', async () => {
    const meta = utf8('{"a": 1}');
    const p = await Pack.open(await makePack([{ kind: 'META', codec: 1, elementType: 0, rank: 1, dims: [8], payload: zstdRawFrame(meta), rawSize: 1n << 60n }]));
    expect((await error(() => p.decode(p.entries[0]!))).message).toMatch(/zstd frame holds 8 bytes but raw_size is 1152921504606846976$/);
    const claim = zstdRawFrame(meta, { contentSize: 2 ** 40 });
    const q = await Pack.open(await makePack([{ kind: 'META', codec: 1, elementType: 0, rank: 1, dims: [8], payload: claim, rawSize: 2 ** 40 }]));
    expect((await error(() => q.decode(q.entries[0]!))).message).toMatch(/zstd blocks cannot produce raw_size 1099511627776$/);
  });

  it('zstd without the feature bit is refused at open', async () => {
    const e = await error(async () => Pack.open(await makePack([svol(frame)], { requiredFeatures: 0n })));
    expect(e.code).toBe('corrupt');
    expect(e.message).toMatch(/uses zstd but the header does not require the zstd feature$/);
  });
});
