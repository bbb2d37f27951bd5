// The brain sample pack (format 1.2, 43 MB): every section verifies and decodes, every view
// returns the shapes `limner-play info --json` reports, info itself matches, and a spread of
// truncations is refused.
import { beforeAll, describe, expect, it } from 'vitest';
import {
  Pack, PackError, packInfo, readAtlas, readBoundary, readBricks, readGradients, readLabels, readObjects, readOpacity,
  readTiling, readViews, readVolume,
} from '../../src/pack';
import { SCENE_KINDS } from '../../src/scene';
import { brainPackPath, cppInfo, readBytes } from './helpers';

type Section = { kind: string; dims: number[]; params: number[]; raw_size: number; element_type: string; channels: number; value_range: number[] };

describe('brain sample pack', () => {
  let path = '';
  let bytes: Uint8Array;
  let p: Pack;
  let info: Record<string, any>;
  const section = (kind: string) => (info.sections as Section[]).find((s) => s.kind === kind)!;

  beforeAll(async () => {
    path = brainPackPath();
    bytes = readBytes(path);
    p = await Pack.open(bytes, path);
    info = cppInfo(path);
  });

  it('opens; packInfo equals limner-play info --json', () => {
    expect(p.versionMajor).toBe(1);
    expect(packInfo(p)).toEqual(info);
  });

  it('every checksum holds and every section decodes to raw_size', () => {
    p.verifyAll();
    for (const e of p.entries) expect(p.decode(e, { verify: false }).length, e.kind).toBe(e.rawSize);
  });

  it('is laid out to stream: the table after the header, MASK and META after every drawn section', () => {
    expect(p.tableOffset).toBe(128);
    const start = (kind: string) => p.find(kind)!.offset;
    for (const e of p.entries)
      if (!['MASK', 'META'].includes(e.kind)) expect(e.offset + e.storedSize, e.kind).toBeLessThanOrEqual(Math.min(start('MASK'), start('META')));
    expect(start('MASK')).toBeLessThan(start('META'));
    expect([...SCENE_KINDS]).toEqual(['SVOL', 'GRAD', 'BNDY', 'LABL', 'BRCK', 'TILE', 'ATLS', 'OBJS', 'OTFN', 'VIEW']);
  });

  it('decodeAhead hands its bytes to one decode; a damaged section still fails there', async () => {
    const q = await Pack.open(bytes, path);
    const svol = q.find('SVOL')!;
    const fresh = p.decode(svol);
    q.decodeAhead(svol);
    const ahead = q.decode(svol);
    expect(Buffer.from(ahead).equals(Buffer.from(fresh))).toBe(true);
    expect(q.decode(svol)).not.toBe(ahead);  // taken once; the next decode is its own
    const damaged = bytes.slice();
    damaged[p.find('ATLS')!.offset + 100] ^= 0xff;
    const d = await Pack.open(damaged, path);
    expect(() => d.decodeAhead(d.find('ATLS')!)).toThrow(/checksum/);
    expect(() => d.decode(d.find('ATLS')!)).toThrow(/ATLS id 0.*checksum is/);
  });

  it('damaged large zstd payloads (the WebAssembly decoder) decode to raw_size or fail as corrupt', async () => {
    const damaged = bytes.slice();
    const q = await Pack.open(damaged, path);  // the table stays intact; decode below skips the section checksum
    for (const kind of ['ATLS', 'BNDY', 'LABL']) {
      const e = p.entries.find((x) => x.kind === kind)!;
      const good = p.decode(e, { verify: false });
      let refused = 0;
      for (let k = 0; k < 24; ++k) {
        const at = e.offset + 16 + Math.floor((((k * 7919) % 997) / 997) * (e.storedSize - 32));
        damaged[at] ^= 0x5a;
        try {
          const out = q.decode(q.entries[e.index], { verify: false });
          expect(out.length).toBe(e.rawSize);
          expect(out.length === good.length && out.every((b, i) => b === good[i])).toBe(false);  // the checksum is what catches these
        } catch (err) {
          expect(err, `${kind} byte ${at}`).toBeInstanceOf(PackError);
          expect((err as PackError).code).toBe('corrupt');
          ++refused;
        } finally {
          damaged[at] ^= 0x5a;
        }
      }
      expect(refused, `${kind}: some damaged frames are refused by the decoder itself`).toBeGreaterThan(0);
    }
  });

  it('every view reads and has the shape info reports', () => {
    const v = readVolume(p);
    const svol = section('SVOL');
    expect(v.dims).toEqual(svol.dims);
    expect(v.elementType).toBe(svol.element_type);
    expect([v.valueMin, v.valueMax]).toEqual(svol.value_range);
    const voxels = v.dims[0] * v.dims[1] * v.dims[2];
    expect(v.data.length).toBe(voxels);
    const objects = readObjects(p)!;
    expect(objects.map((o) => o.name)).toEqual(info.objects.map((o: { name: string }) => o.name));
    const atlas = readAtlas(p, objects)!;
    expect({ slot_size: atlas.slotSize, sets: atlas.setCount, colours: atlas.colours, layers_per_set: atlas.layersPerSet,
      gutter: atlas.gutter, dims: atlas.dims }).toEqual(info.atlas);
    expect(atlas.data.length).toBe(section('ATLS').raw_size);
    const tiling = readTiling(p, atlas)!;
    expect([tiling.dims, tiling.colours, tiling.seed]).toEqual([info.tiling.dims, info.tiling.colours, info.tiling.seed]);
    expect(tiling.cubes.length).toBe(tiling.dims[0] * tiling.dims[1] * tiling.dims[2]);
    const otfn = readOpacity(p, objects)!;
    const o = section('OTFN');
    expect([otfn.entries, otfn.tables]).toEqual([o.dims[0], o.dims[o.dims.length - 1]]);
    expect(otfn.values.length).toBe(o.raw_size / 4);
    const labels = readLabels(p, v.dims, objects.length)!;
    expect(labels.length).toBe(voxels);
    expect(Math.max(...new Set(labels))).toBeLessThanOrEqual(objects.length);
    // The bake leaves GRAD to the player (SVOL params[1] = 1); an older pack stores it.
    const gradients = readGradients(p, v.dims);
    if (v.gradientsDerived) expect(gradients).toBeNull();
    else expect(gradients!.length).toBe(4 * voxels);
    expect(v.gradientsDerived).toBe(info.required_features.includes('derived-gradients'));
    const bricks = readBricks(p, v.dims, objects.length)!;
    const b = section('BRCK');
    expect(bricks.dims).toEqual(b.dims);
    expect(bricks.brick).toBe(b.params[0]);
    expect(bricks.objects.length).toBe(b.params[1]);
    expect(bricks.ranges.length).toBe(2 * b.dims[0]! * b.dims[1]! * b.dims[2]!);
    expect(bricks.offsets.length).toBe(b.dims[0]! * b.dims[1]! * b.dims[2]! + 1);
    const boundary = readBoundary(p, v.dims, objects.length)!;
    expect(boundary.length).toBe(2 * voxels);
    // LABL and BNDY byte 0 name the same object everywhere (SPEC.md LABL).
    for (let i = 0; i < voxels; i += 97) expect(boundary[2 * i]).toBe(labels[i]);
    expect(readViews(p)).toEqual(info.views === undefined ? null : expect.anything());
  });

  it('a spread of truncations is refused as truncated', async () => {
    const n = bytes.length;
    const lengths = new Set<number>([0, 1, 11, 12, 13, 127, 128, 129, p.tableOffset, n - 1]);
    for (let k = 0; k < 200; ++k) lengths.add(Math.floor((n * k) / 200) + (k % 7) * 13);
    expect(lengths.size).toBeGreaterThan(200);
    for (const len of lengths) {
      let code = 'ok';
      try {
        await Pack.open(bytes.subarray(0, len));
      } catch (e) {
        code = e instanceof PackError ? e.code : String(e);
      }
      expect(code, `length ${len}`).toBe('truncated');
    }
  });
});
