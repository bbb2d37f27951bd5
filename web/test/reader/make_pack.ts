// Test-only pack writer (SPEC.md sections 3, 4, 6): header, sections at 64-byte boundaries, the
// table last, every checksum. Fields can be overridden to build damaged packs whose checksums
// still hold, so that the structural and payload checks behind them are reached.
import * as C from '../../src/pack/contract';
import { initHasher, xxh64 } from '../../src/pack/util';

const H = C.FileHeader, E = C.SectionEntry;  // byte offsets, generated from pack_format.h

export interface SectionSpec {
  kind: string;
  id?: number;
  codec?: number;
  elementType: number;
  channels?: number;
  rank: number;
  dims: number[];
  spacing?: number[];
  valueRange?: [number, number];
  params?: number[];
  payload: Uint8Array; // the stored bytes
  rawSize?: number | bigint; // default: payload length
  offset?: number | bigint; // default: the next 64-byte boundary
  checksum?: bigint; // default: xxHash64 of the payload
}

export interface PackOptions {
  versionMajor?: number;
  versionMinor?: number;
  headerSize?: number;
  entrySize?: number;
  requiredFeatures?: bigint;
  optionalFeatures?: bigint;
}

const align = (v: number) => Math.ceil(v / C.kSectionAlignment) * C.kSectionAlignment;

export async function makePack(sections: SectionSpec[], o: PackOptions = {}): Promise<Uint8Array> {
  await initHasher();
  const headerSize = o.headerSize ?? H.size, entrySize = o.entrySize ?? E.size;
  let at = align(headerSize);
  const placed = sections.map((s) => {
    const off = s.offset !== undefined ? Number(s.offset) : at;
    if (s.offset === undefined) at = align(at + s.payload.length);
    return off;
  });
  const tableOffset = at;
  const fileSize = tableOffset + sections.length * entrySize;
  const b = new Uint8Array(fileSize);
  const dv = new DataView(b.buffer);
  sections.forEach((s, i) => {
    if (s.offset === undefined) b.set(s.payload, placed[i]!);
    const e = tableOffset + i * entrySize;
    for (let k = 0; k < 4; ++k) b[e + E.kind + k] = s.kind.charCodeAt(k);
    dv.setUint32(e + E.id, s.id ?? 0, true);
    b[e + E.codec] = s.codec ?? C.kCodecNone;
    b[e + E.element_type] = s.elementType;
    b[e + E.channels] = s.channels ?? 1;
    b[e + E.rank] = s.rank;
    dv.setBigUint64(e + E.offset, BigInt(s.offset ?? placed[i]!), true);
    dv.setBigUint64(e + E.stored_size, BigInt(s.payload.length), true);
    dv.setBigUint64(e + E.raw_size, BigInt(s.rawSize ?? s.payload.length), true);
    dv.setBigUint64(e + E.checksum, s.checksum ?? xxh64(s.payload), true);
    for (let d = 0; d < 4; ++d) dv.setUint32(e + E.dims + 4 * d, s.dims[d] ?? 1, true);
    const sp = s.spacing ?? [1, 1, 1];
    for (let d = 0; d < 3; ++d) dv.setFloat32(e + E.spacing + 4 * d, sp[d]!, true);
    const vr = s.valueRange ?? [0, 0];
    dv.setFloat32(e + E.value_range, vr[0], true);
    dv.setFloat32(e + E.value_range + 4, vr[1], true);
    (s.params ?? []).forEach((p, k) => dv.setUint32(e + E.params + 4 * k, p, true));
  });
  b.set(C.kIdentifier, H.identifier);
  dv.setUint16(H.version_major, o.versionMajor ?? C.kVersionMajor, true);
  dv.setUint16(H.version_minor, o.versionMinor ?? C.kVersionMinor, true);
  dv.setUint32(H.header_size, headerSize, true);
  dv.setUint32(H.entry_size, entrySize, true);
  dv.setBigUint64(H.file_size, BigInt(fileSize), true);
  dv.setBigUint64(H.table_offset, BigInt(tableOffset), true);
  dv.setUint32(H.section_count, sections.length, true);
  const zstd = sections.some((s) => s.codec === C.kCodecZstd) ? BigInt(C.kFeatureZstd) : 0n;
  dv.setBigUint64(H.required_features, o.requiredFeatures ?? zstd, true);
  dv.setBigUint64(H.optional_features, o.optionalFeatures ?? 0n, true);
  reseal(b);
  return b;
}

/** test/format/reseal.h: recompute the table and header checksums after a patch (in place). */
export function reseal(b: Uint8Array): boolean {
  if (b.length < H.size) return false;
  const dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
  const n = BigInt(b.length);
  const headerSize = dv.getUint32(H.header_size, true), entrySize = dv.getUint32(H.entry_size, true);
  const tableOffset = dv.getBigUint64(H.table_offset, true);
  const table = BigInt(dv.getUint32(H.section_count, true)) * BigInt(entrySize);
  if (tableOffset <= n && table <= n - tableOffset)
    dv.setBigUint64(H.table_checksum, xxh64(b.subarray(Number(tableOffset), Number(tableOffset + table))), true);
  const at = H.header_checksum;
  let covered = b.slice(0, at);
  if (headerSize > H.size && headerSize <= b.length) {
    const joined = new Uint8Array(at + headerSize - H.size);
    joined.set(covered, 0);
    joined.set(b.subarray(H.size, headerSize), at);
    covered = joined;
  }
  dv.setBigUint64(at, xxh64(covered), true);
  return true;
}

/** One zstd frame of raw blocks that records its content size (no compressor needed). */
export function zstdRawFrame(payload: Uint8Array, opts: { contentSize?: number | null; checksum?: boolean } = {}): Uint8Array {
  const parts: number[] = [0x28, 0xb5, 0x2f, 0xfd];
  const cs = opts.contentSize === undefined ? payload.length : opts.contentSize;
  if (cs === null) {
    parts.push(0x00 | (opts.checksum ? 4 : 0), 0x58); // no content size, window 2^21
  } else {
    parts.push(0xe0 | (opts.checksum ? 4 : 0)); // single segment, 8-byte content size
    let v = BigInt(cs);
    for (let i = 0; i < 8; ++i) parts.push(Number(v & 0xffn)), (v >>= 8n);
  }
  const max = 128 * 1024;
  let pos = 0;
  do {
    const len = Math.min(max, payload.length - pos);
    const last = pos + len >= payload.length ? 1 : 0;
    const bh = last | (0 << 1) | (len << 3);
    parts.push(bh & 0xff, (bh >> 8) & 0xff, (bh >> 16) & 0xff);
    for (let i = 0; i < len; ++i) parts.push(payload[pos + i]!);
    pos += len;
  } while (pos < payload.length);
  if (opts.checksum) parts.push(0, 0, 0, 0);
  return new Uint8Array(parts);
}

export const utf8 = (s: string) => new TextEncoder().encode(s);
