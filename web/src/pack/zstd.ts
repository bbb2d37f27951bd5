// Decoding one zstd frame (SPEC.md section 6): the frame header's content size and the block
// headers are read here first, so that a section is refused before anything is allocated when
// the frame cannot hold raw_size; then the decoded size is checked. Large sections decode with
// zstd itself compiled to WebAssembly (zstddec, several times faster on the brain's ATLS and BNDY);
// small ones, and every one before zstddec is ready, with fzstd (pure JS, exact error messages).
import { Decompress } from 'fzstd';
import { ZSTDDecoder } from 'zstddec';
import { PackError } from './errors';

const kWasmFrom = 64 << 10;  // raw bytes from which a section decodes with zstddec
let wasm: ZSTDDecoder | null = null;
let wasmPromise: Promise<void> | null = null;

/** Starts zstddec once (Pack.open awaits it); a browser without WebAssembly keeps fzstd. */
export function initZstd(): Promise<void> {
  if (!wasmPromise) {
    const d = new ZSTDDecoder();
    wasmPromise = d.init().then(() => { wasm = d; }, () => {});
  }
  return wasmPromise;
}

const MAGIC = 0xfd2fb528;
const BLOCK_SIZE_MAX = 128 * 1024;

export interface FrameInfo {
  contentSize: bigint | null; // null: the frame does not record it
  windowSize: bigint;         // window size from the header (content size for a single-segment frame)
  windowAt: number;           // byte of the window descriptor, -1 for a single-segment frame
  frameSize: number;          // bytes of the frame (header, blocks, checksum); -1 when the blocks are malformed
  bound: bigint;              // the most bytes the blocks can produce
}

/** The frame header of `d`, or a string saying why it is not a zstd frame (ZSTD_getFrameContentSize == ERROR). */
export function inspectFrame(d: Uint8Array): FrameInfo | string {
  if (d.length < 5) return 'not a zstd frame';
  const magic = (d[0]! | (d[1]! << 8) | (d[2]! << 16) | (d[3]! << 24)) >>> 0;
  if (magic !== MAGIC) return 'not a zstd frame';
  const fhd = d[4]!;
  const fcsFlag = fhd >> 6, single = (fhd >> 5) & 1, reserved = (fhd >> 3) & 1, checksum = (fhd >> 2) & 1, dictFlag = fhd & 3;
  if (reserved) return 'not a zstd frame';
  const dictBytes = [0, 1, 2, 4][dictFlag]!;
  const fcsBytes = [single ? 1 : 0, 2, 4, 8][fcsFlag]!;
  const headerSize = 5 + (single ? 0 : 1) + dictBytes + fcsBytes;
  if (d.length < headerSize) return 'not a zstd frame';
  let pos = 5;
  let windowSize = 0n;
  if (!single) {
    const wd = d[pos++]!;
    const windowLog = 10 + (wd >> 3);
    const base = 1n << BigInt(windowLog);
    windowSize = base + (base / 8n) * BigInt(wd & 7);
  }
  pos += dictBytes;
  let contentSize: bigint | null = null;
  if (fcsBytes > 0) {
    let v = 0n;
    for (let i = 0; i < fcsBytes; ++i) v |= BigInt(d[pos + i]!) << BigInt(8 * i);
    if (fcsBytes === 2) v += 256n;
    contentSize = v;
  }
  pos = headerSize;
  if (single) windowSize = contentSize ?? 0n;
  const blockMax = windowSize < BigInt(BLOCK_SIZE_MAX) ? windowSize : BigInt(BLOCK_SIZE_MAX);
  // Walk the blocks (ZSTD_findFrameCompressedSize) and bound what they can produce.
  let bound = 0n;
  for (;;) {
    if (pos + 3 > d.length) return { contentSize, windowSize, windowAt: single ? -1 : 5, frameSize: -1, bound };
    const bh = d[pos]! | (d[pos + 1]! << 8) | (d[pos + 2]! << 16);
    pos += 3;
    const last = bh & 1, type = (bh >> 1) & 3, size = bh >>> 3;
    if (type === 3) return { contentSize, windowSize, windowAt: single ? -1 : 5, frameSize: -1, bound };
    if (type === 0) { pos += size; bound += BigInt(size); }
    else if (type === 1) { pos += 1; bound += BigInt(size); }
    else { pos += size; bound += blockMax; }
    if (pos > d.length) return { contentSize, windowSize, windowAt: single ? -1 : 5, frameSize: -1, bound };
    if (last) break;
  }
  if (checksum) pos += 4;
  if (pos > d.length) return { contentSize, windowSize, windowAt: single ? -1 : 5, frameSize: -1, bound };
  return { contentSize, windowSize, windowAt: single ? -1 : 5, frameSize: pos, bound };
}

/**
 * Decodes `stored` (one zstd frame) into exactly `rawSize` bytes; `name` prefixes the messages
 * (the wording of PackReader::read in format/src/pack_reader.cpp).
 */
export function decodeZstd(stored: Uint8Array, rawSizeBig: bigint, name: string): Uint8Array {
  const info = inspectFrame(stored);
  if (typeof info === 'string') throw new PackError('corrupt', `${name}: stored bytes are not a zstd frame`);
  if (info.contentSize === null) throw new PackError('corrupt', `${name}: zstd frame does not record its content size`);
  if (info.contentSize !== rawSizeBig)
    throw new PackError('corrupt', `${name}: zstd frame holds ${info.contentSize} bytes but raw_size is ${rawSizeBig}`);
  if (info.frameSize !== stored.length)
    throw new PackError('corrupt', `${name}: stored bytes are not exactly one zstd frame`);
  // The block headers bound what the frame can produce: refuse before allocating an absurd size.
  if (info.bound < rawSizeBig)
    throw new PackError('corrupt', `${name}: zstd blocks cannot produce raw_size ${rawSizeBig}`);
  const rawSize = Number(rawSizeBig); // <= the bound, which the stored bytes limit: exact
  if (wasm && rawSize >= kWasmFrom) {
    // ZSTD_decompress into a buffer of exactly raw_size: it needs no window of its own, and a
    // failure returns an error code, which comes back as fewer bytes than raw_size.
    let out: Uint8Array;
    try {
      out = wasm.decode(stored, rawSize);
    } catch (err) {
      throw new PackError('out_of_memory', `${name}: cannot allocate ${rawSize} bytes to decode: ${err instanceof Error ? err.message : String(err)}`);
    }
    if (out.length !== rawSize) throw new PackError('corrupt', `${name}: zstd: the frame does not decode (${out.length} of raw_size ${rawSize} bytes)`);
    return out;
  }
  let out: Uint8Array;
  try {
    out = new Uint8Array(rawSize);
  } catch {
    throw new PackError('out_of_memory', `${name}: cannot allocate ${rawSize} bytes`);
  }
  // fzstd allocates the frame's whole window; a window far larger than the content (which no
  // encoder writes, but a damaged header may claim) would allocate up to 2 GiB for nothing. Every
  // back-reference lies within the content, so the smallest window >= max(content, 128 KiB) decodes
  // the same (the block size limit stays 128 KiB).
  let frame = stored;
  const need = BigInt(Math.max(rawSize, BLOCK_SIZE_MAX));
  if (info.windowAt >= 0 && info.windowSize > need) {
    frame = stored.slice();
    frame[info.windowAt] = smallestWindowDescriptor(need);
  }
  let got = 0;
  const stream = new Decompress((chunk: Uint8Array) => {
    if (got + chunk.length <= rawSize) out.set(chunk, got);
    got += chunk.length;
  });
  try {
    stream.push(frame, true);
  } catch (err) {
    if (err instanceof RangeError && /allocat|memory|Array buffer/i.test(err.message))
      throw new PackError('out_of_memory', `${name}: cannot allocate memory to decode: ${err.message}`);
    throw new PackError('corrupt', `${name}: zstd: ${err instanceof Error ? err.message : String(err)}`);
  }
  if (got !== rawSize) throw new PackError('corrupt', `${name}: decoded ${got} bytes, raw_size is ${rawSize}`);
  return out;
}

function smallestWindowDescriptor(need: bigint): number {
  for (let wd = 0; wd < 256; ++wd) {
    const base = 1n << BigInt(10 + (wd >> 3));
    if (base + (base / 8n) * BigInt(wd & 7) >= need) return wd;
  }
  return 255;
}
