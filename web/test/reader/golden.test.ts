// The committed golden packs (tests/golden): what the C++ tests expect of each, and the same
// description `limner-play info --json` gives.
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import {
  Pack, PackError, packInfo, readAtlas, readBoundary, readBricks, readGradients, readLabels, readObjects, readOpacity,
  readTiling, readViews, readVolume,
} from '../../src/pack';
import { cppInfo, GOLDEN_DIR, readBytes, stripPath } from './helpers';

const golden = (name: string) => join(GOLDEN_DIR, name);

async function openError(bytes: Uint8Array): Promise<PackError> {
  try {
    await Pack.open(bytes);
  } catch (e) {
    if (e instanceof PackError) return e;
    throw e;
  }
  throw new Error('the pack opened');
}

describe('golden packs', () => {
  it('golden_v1_0 opens with the header and table the C++ test expects', async () => {
    const p = await Pack.open(readBytes(golden('golden_v1_0.limner')), 'golden_v1_0.limner');
    expect([p.versionMajor, p.versionMinor, p.headerSize, p.entrySize, p.sectionCount]).toEqual([1, 0, 128, 128, 7]);
    expect(p.requiredFeatures).toBe(1n);
    expect(p.entries.map((e) => e.kind)).toEqual(['META', 'SVOL', 'MASK', 'TILE', 'ATLS', 'OBJS', 'OTFN']);
    p.verifyAll();
    const v = readVolume(p);
    expect(v.dims).toEqual([8, 6, 4]);
    expect(v.spacing).toEqual([0.5, 0.75, 1.25]);
    expect(v.elementType).toBe('u8');
    for (let z = 0; z < 4; ++z)
      for (let y = 0; y < 6; ++y)
        for (let x = 0; x < 8; ++x) expect(v.data[x + 8 * (y + 6 * z)]).toBe((x * 7 + y * 13 + z * 29) % 251);
    const objects = readObjects(p)!;
    expect(objects.map((o) => [o.label, o.name, o.flags])).toEqual([[1, 'left', objects[0]!.flags], [2, 'right', 5]]);
    expect(objects[1]!.renderScale).toBe(3);
    expect(objects[1]!.silhouetteRgb[0]).toBe(Math.fround(0.1));
    expect(objects[1]!.inputHash).toBe(0x22n);
    const atlas = readAtlas(p, objects)!;
    expect([atlas.slotSize, atlas.setCount, atlas.colours, atlas.layersPerSet, atlas.gutter]).toEqual([2, 2, 2, 1, 0]);
    expect(atlas.data.length).toBe(8 * 8 * 4 * 4);
    const tiling = readTiling(p, atlas)!;
    expect(Array.from(tiling.cubes)).toEqual([0, 13, 0, 11, 2, 9, 0, 9, 2, 7, 8, 5, 4, 15, 12, 3, 10, 13]);
    expect(tiling.seed).toBe(1234);
    const otfn = readOpacity(p, objects)!;
    expect([otfn.entries, otfn.gradientBins, otfn.tables]).toEqual([8, 1, 2]);
    for (let n = 0; n < 8; ++n) {
      expect(otfn.values[n]).toBe(Math.fround(n / 7));
      expect(otfn.values[n + 8]).toBe(n >= 4 ? 1 : 0);
    }
    // A 1.0 pack: no GPU-ready sections, no BNDY, no VIEW.
    expect(readLabels(p, v.dims, 2)).toBeNull();
    expect(readGradients(p, v.dims)).toBeNull();
    expect(readBricks(p, v.dims, 2)).toBeNull();
    expect(readBoundary(p, v.dims, 2)).toBeNull();
    expect(readViews(p)).toBeNull();
    const meta = new TextDecoder().decode(p.decode(p.find('META')!));
    expect(JSON.parse(meta)).toBeTypeOf('object');
  });

  it('future_v1_1 (a newer minor: larger header and entries, an unknown kind) opens', async () => {
    const p = await Pack.open(readBytes(golden('future_v1_1.limner')));
    expect([p.versionMinor, p.headerSize, p.entrySize, p.entries.length]).toEqual([1, 192, 160, 2]);
    expect(p.entries[0]!.kind).toBe('FUTR');
    p.verifyAll();
    const v = readVolume(p);
    expect(v.data.length).toBe(8 * 6 * 4);
    expect(v.data[1 + 8 * (2 + 6 * 3)]).toBe((7 + 26 + 87) % 251);
  });

  it('future_v2_0 is unsupported_version and future_feature unsupported_feature, with the C++ messages', async () => {
    for (const [name, code] of [['future_v2_0.limner', 'unsupported_version'], ['future_feature.limner', 'unsupported_feature']]) {
      const path = golden(name!);
      const e = await openError(readBytes(path));
      expect(e.code).toBe(code);
      const cpp = cppInfo(path);
      expect(cpp.error).toBe(code);
      expect(e.message).toBe(stripPath(cpp.message as string, path));
    }
    expect((await openError(readBytes(golden('future_v2_0.limner')))).message).toBe('pack format 2.0 is newer than this reader (1.2)');
  });

  it.each(['golden_v1_0.limner', 'future_v1_1.limner'])('packInfo(%s) equals limner-play info --json', async (name) => {
    const path = golden(name);
    const p = await Pack.open(readBytes(path), path);
    expect(packInfo(p)).toEqual(cppInfo(path));
  });
});
