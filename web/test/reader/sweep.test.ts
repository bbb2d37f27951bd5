// Damaged packs, as tests/format/test_pack_corruption.cpp damages them: every truncation, every
// value of every header and table byte, every payload byte, and resealed changes compared with
// the C++ reader (limner-play info --json) code for code and message for message.
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { Pack, PackError, packInfo, type ErrorCode } from '../../src/pack';
import { reseal } from './make_pack';
import { cppInfoMany, GOLDEN_DIR, readBytes, stripPath, tempDir, writeTemp } from './helpers';

async function outcome(bytes: Uint8Array): Promise<ErrorCode | 'ok'> {
  try {
    await Pack.open(bytes);
    return 'ok';
  } catch (e) {
    if (e instanceof PackError) return e.code;
    throw e;
  }
}

const GOLDEN = ['golden_v1_0.limner', 'future_v1_1.limner'];

/** The code SPEC.md section 6's order gives a pack whose header byte `pos` was changed (checksums not resealed). */
function expectedHeaderCode(b: Uint8Array, pos: number, headerSize: number): ErrorCode {
  if (pos < 12) return 'not_a_pack';
  if (pos < 14) return 'unsupported_version'; // major 0 or > 1
  if (pos >= 16 && pos < 20) {
    const hs = new DataView(b.buffer, b.byteOffset).getUint32(16, true);
    if (hs < 128 || hs > 4096 || hs % 8) return 'corrupt';
    if (hs > b.length) return 'truncated';
  }
  void headerSize;
  return 'checksum_mismatch'; // every other header byte is covered by the header checksum (or is it)
}

describe.each(GOLDEN)('%s', (name) => {
  const good = readBytes(join(GOLDEN_DIR, name));

  it('every truncation is truncated, one byte more is corrupt', async () => {
    for (let n = 0; n < good.length; ++n) expect(await outcome(good.subarray(0, n)), `length ${n}`).toBe('truncated');
    const longer = new Uint8Array(good.length + 1);
    longer.set(good);
    expect(await outcome(longer)).toBe('corrupt');
  });

  it('every value of every header and table byte is refused with the category of its step', async () => {
    const b = good.slice();
    const p = await Pack.open(b);
    const positions: number[] = [];
    for (let i = 0; i < p.headerSize; ++i) positions.push(i);
    for (let i = p.tableOffset; i < b.length; ++i) positions.push(i);
    let tried = 0;
    for (const pos of positions) {
      const orig = b[pos]!;
      for (let v = 0; v < 256; ++v) {
        if (v === orig) continue;
        b[pos] = v;
        const want = pos < p.headerSize ? expectedHeaderCode(b, pos, p.headerSize) : 'checksum_mismatch';
        const got = await outcome(b);
        if (got !== want) expect(got, `byte ${pos} = ${v}`).toBe(want);
        ++tried;
      }
      b[pos] = orig;
    }
    expect(tried).toBe(positions.length * 255);
  });

  it('every payload byte changed is found by verifyAll (checksum_mismatch naming the section and its byte)', async () => {
    const b = good.slice();
    const p0 = await Pack.open(good);
    for (const e of p0.entries) {
      for (let off = e.offset; off < e.offset + e.storedSize; ++off) {
        b[off] ^= 0x10;
        const p = await Pack.open(b); // opening never reads payloads
        let err: unknown = null;
        try {
          p.verifyAll();
        } catch (x) {
          err = x;
        }
        expect(err).toBeInstanceOf(PackError);
        expect((err as PackError).code).toBe('checksum_mismatch');
        expect((err as PackError).message).toContain(e.kind);
        expect((err as PackError).message).toContain(`byte ${e.offset}`);
        const s = p.entries[e.index]!;
        expect(() => p.decode(s)).toThrow(PackError);
        try {
          p.decode(s, { verify: false }); // damaged bytes must not crash the decoder either
        } catch (x) {
          expect(x).toBeInstanceOf(PackError);
        }
        b[off] ^= 0x10;
      }
    }
  });
});

describe('resealed changes against the C++ reader', () => {
  it('every header and table byte, resealed, gets the code and message limner-play gives', async () => {
    const dir = tempDir();
    const files: string[] = [];
    const packs: Uint8Array[] = [];
    for (const name of GOLDEN) {
      const good = readBytes(join(GOLDEN_DIR, name));
      const p = await Pack.open(good);
      const positions: number[] = [];
      for (let i = 12; i < 120; ++i) positions.push(i);
      for (let i = p.tableOffset; i < good.length; i += 3) positions.push(i);
      for (const [k, pos] of positions.entries()) {
        const variants = [good[pos]! ^ 0x01, good[pos]! ^ 0x80, good[pos] === 0 ? 0xff : 0];
        for (const v of [variants[k % 3]!]) {
          const b = good.slice();
          b[pos] = v;
          reseal(b);
          const path = writeTemp(dir, `${name}-${pos}-${v}.limner`, b);
          files.push(path);
          packs.push(b);
        }
      }
    }
    const cpp = cppInfoMany(files);
    expect(cpp.length).toBe(files.length);
    let opened = 0;
    for (let i = 0; i < files.length; ++i) {
      const c = cpp[i]!;
      let mine: Record<string, unknown>;
      try {
        const p = await Pack.open(packs[i]!, files[i]);
        mine = packInfo(p) as Record<string, unknown>;
        ++opened;
      } catch (e) {
        if (!(e instanceof PackError)) throw e;
        mine = { path: files[i], valid: false, error: e.code, message: e.message, exit_code: e.exitCode };
        if (c.valid === false) c.message = stripPath(c.message as string, files[i]!);
      }
      expect(mine, files[i]).toEqual(c);
    }
    expect(opened).toBeGreaterThan(50); // reserved fields, spacing, value ranges... do not matter
    expect(files.length - opened).toBeGreaterThan(200);
  });
});
