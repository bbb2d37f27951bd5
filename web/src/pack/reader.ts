// Pack: opens a Limner pack held in memory and checks its header and section table, in the order
// of SPEC.md section 6 "Reader conformance" (never its payloads), then hands out sections:
// stored bytes, checksum verification and decoding. Written from format/SPEC.md; the messages
// follow format/src/pack_reader.cpp so that both readers name a fault the same way.
import { PackError, corrupt } from './errors';
import {
  CODEC_NONE, CODEC_ZSTD, ENTRY_SIZE, FEATURE_ATLAS_GUTTER, FEATURE_METRIC_LOOKUP, FEATURE_OBLIQUE_TILING, FEATURE_VOLUME_OFFSET, FEATURE_DERIVED_GRADIENTS, FEATURE_ZSTD, HEADER_SIZE, IDENTIFIER, KNOWN_FEATURES,
  MAX_HEADER_OR_ENTRY_SIZE, READER_MAJOR, READER_VERSION, SECTION_ALIGNMENT, TILING_METRIC_SPACE, TILING_OBLIQUE, volumeGradientsDerived,
} from './format';
import { FileHeader as H } from './contract';
import { checkEntryShape, readRawEntry, type RawEntry } from './shape';
import { fourccCode, hex0x, initHasher, xxh64 } from './util';
import { decodeZstd, initZstd } from './zstd';

export interface SectionEntry {
  index: number;
  kind: string; // FourCC, non-printable bytes as \xHH
  kindCode: number;
  id: number;
  codec: number;
  elementType: number;
  channels: number;
  rank: number;
  flags: number;
  offset: number;
  storedSize: number;
  rawSize: number;     // exact up to 2^53; see rawSizeBig
  rawSizeBig: bigint;  // raw_size as stored (u64): a zstd section may claim any size, refused when decoded
  checksum: bigint;
  dims: [number, number, number, number];
  spacing: [number, number, number];
  valueRange: [number, number];
  params: number[]; // 6 x u32
}

const HEADER_CHECKSUM_AT = H.header_checksum;

/** xxHash64 of header bytes [0, 120) followed by [128, header_size). */
function headerChecksum(head: Uint8Array, headerSize: number): bigint {
  if (headerSize <= HEADER_SIZE) return xxh64(head.subarray(0, HEADER_CHECKSUM_AT));
  const joined = new Uint8Array(HEADER_CHECKSUM_AT + headerSize - HEADER_SIZE);
  joined.set(head.subarray(0, HEADER_CHECKSUM_AT), 0);
  joined.set(head.subarray(HEADER_SIZE, headerSize), HEADER_CHECKSUM_AT);
  return xxh64(joined);
}

function describe(e: { kind: string; id: number }, index: number, entryOffset: bigint | number, offset: bigint | number): string {
  return `section ${index} (${e.kind} id ${e.id}, table entry at byte ${entryOffset}, data at byte ${offset})`;
}

function toEntry(r: RawEntry, index: number): SectionEntry {
  return {
    index, kind: r.kind, kindCode: r.kindCode, id: r.id, codec: r.codec, elementType: r.elementType, channels: r.channels,
    rank: r.rank, flags: r.flags, offset: Number(r.offset), storedSize: Number(r.storedSize), rawSize: Number(r.rawSize), rawSizeBig: r.rawSize,
    checksum: r.checksum, dims: r.dims, spacing: r.spacing, valueRange: r.valueRange, params: r.params,
  };
}

export class Pack {
  readonly name: string;
  readonly bytes: Uint8Array;
  readonly versionMajor: number;
  readonly versionMinor: number;
  readonly headerSize: number;
  readonly entrySize: number;
  readonly fileSize: number;
  readonly tableOffset: number;
  readonly sectionCount: number;
  readonly requiredFeatures: bigint;
  readonly optionalFeatures: bigint;
  readonly headerChecksum: bigint;
  readonly tableChecksum: bigint;
  readonly entries: SectionEntry[];

  private constructor(name: string, bytes: Uint8Array, f: {
    versionMajor: number; versionMinor: number; headerSize: number; entrySize: number; fileSize: number;
    tableOffset: number; sectionCount: number; requiredFeatures: bigint; optionalFeatures: bigint;
    headerChecksum: bigint; tableChecksum: bigint; entries: SectionEntry[];
  }) {
    this.name = name;
    this.bytes = bytes;
    this.versionMajor = f.versionMajor;
    this.versionMinor = f.versionMinor;
    this.headerSize = f.headerSize;
    this.entrySize = f.entrySize;
    this.fileSize = f.fileSize;
    this.tableOffset = f.tableOffset;
    this.sectionCount = f.sectionCount;
    this.requiredFeatures = f.requiredFeatures;
    this.optionalFeatures = f.optionalFeatures;
    this.headerChecksum = f.headerChecksum;
    this.tableChecksum = f.tableChecksum;
    this.entries = f.entries;
  }

  /** Opens `bytes` (the whole file). Reads the header and the table only. */
  static async open(bytes: Uint8Array, name = 'pack'): Promise<Pack> {
    await Promise.all([initHasher(), initZstd()]);
    return Pack.parse(bytes, name);
  }

  private static parse(bytes: Uint8Array, name: string): Pack {
    const n = bytes.length;
    const N = BigInt(n);
    // 1. identifier, then a whole 128-byte header
    const idLen = Math.min(n, IDENTIFIER.length);
    for (let i = 0; i < idLen; ++i) {
      if (bytes[i] !== IDENTIFIER[i]) {
        const limner = n >= 7 && String.fromCharCode(...bytes.subarray(1, 7)) === 'LIMNER';
        if (limner) throw new PackError('not_a_pack', 'identifier bytes 0..11 are damaged (was the file transferred in text mode?)');
        throw new PackError('not_a_pack', 'not a Limner pack: identifier bytes 0..11 do not match');
      }
    }
    if (n < HEADER_SIZE) throw new PackError('truncated', `file is ${n} bytes, shorter than the ${HEADER_SIZE}-byte header`);
    const head = bytes.subarray(0, Math.min(n, MAX_HEADER_OR_ENTRY_SIZE));
    const dv = new DataView(head.buffer, head.byteOffset, head.byteLength);
    const versionMajor = dv.getUint16(H.version_major, true), versionMinor = dv.getUint16(H.version_minor, true);
    const headerSize = dv.getUint32(H.header_size, true), entrySize = dv.getUint32(H.entry_size, true);
    const fileSize = dv.getBigUint64(H.file_size, true), tableOffset = dv.getBigUint64(H.table_offset, true);
    const sectionCount = dv.getUint32(H.section_count, true);
    const requiredFeatures = dv.getBigUint64(H.required_features, true), optionalFeatures = dv.getBigUint64(H.optional_features, true);
    const tableChecksum = dv.getBigUint64(H.table_checksum, true), storedHeaderChecksum = dv.getBigUint64(H.header_checksum, true);
    // 2. version
    const packVersion = `${versionMajor}.${versionMinor}`;
    if (versionMajor > READER_MAJOR)
      throw new PackError('unsupported_version', `pack format ${packVersion} is newer than this reader (${READER_VERSION})`);
    if (versionMajor < 1)
      throw new PackError('unsupported_version', `pack format ${packVersion} is not supported by this reader (${READER_VERSION})`);
    // 3. header size, header checksum
    if (headerSize < HEADER_SIZE || headerSize > MAX_HEADER_OR_ENTRY_SIZE || headerSize % 8)
      throw corrupt(`header_size ${headerSize} (header byte ${H.header_size}) is not a multiple of 8 in ${HEADER_SIZE}..${MAX_HEADER_OR_ENTRY_SIZE}`);
    if (headerSize > n) throw new PackError('truncated', `file is ${n} bytes, shorter than its ${headerSize}-byte header`);
    const hsum = headerChecksum(head, headerSize);
    if (hsum !== storedHeaderChecksum)
      throw new PackError('checksum_mismatch',
        `header checksum (byte ${H.header_checksum}) is ${hex0x(storedHeaderChecksum)} but the header hashes to ${hex0x(hsum)}`);
    // 4. file size
    if (N < fileSize) throw new PackError('truncated', `file is ${n} bytes but its header (byte ${H.file_size}) says ${fileSize}`);
    if (N > fileSize) throw corrupt(`file is ${n} bytes, longer than the file_size ${fileSize} its header (byte ${H.file_size}) gives`);
    // 5. required features
    const unknown = requiredFeatures & ~KNOWN_FEATURES;
    if (unknown)
      throw new PackError('unsupported_feature',
        `pack requires feature bits ${hex0x(unknown)} (header byte ${H.required_features}) unknown to this reader (${READER_VERSION})`);
    // 6. entry size, table placement
    if (entrySize < ENTRY_SIZE || entrySize > MAX_HEADER_OR_ENTRY_SIZE || entrySize % 8)
      throw corrupt(`entry_size ${entrySize} (header byte ${H.entry_size}) is not a multiple of 8 in ${ENTRY_SIZE}..${MAX_HEADER_OR_ENTRY_SIZE}`);
    if (tableOffset % SECTION_ALIGNMENT) throw corrupt(`table_offset ${tableOffset} (header byte ${H.table_offset}) is not a multiple of ${SECTION_ALIGNMENT}`);
    if (tableOffset < BigInt(headerSize)) throw corrupt(`table_offset ${tableOffset} overlaps the header`);
    const tableBytes = BigInt(sectionCount) * BigInt(entrySize);
    if (tableOffset > fileSize || tableBytes > fileSize - tableOffset)
      throw corrupt(`section table at byte ${tableOffset} (${sectionCount} entries of ${entrySize} bytes) runs past the end of the file at byte ${fileSize}`);
    // From here every offset is inside the file, so below 2^53.
    const tableAt = Number(tableOffset), tableLen = Number(tableBytes);
    const table = bytes.subarray(tableAt, tableAt + tableLen);
    // 7. table checksum
    const tsum = xxh64(table);
    if (tsum !== tableChecksum)
      throw new PackError('checksum_mismatch',
        `section table checksum (header byte ${H.table_checksum}) is ${hex0x(tableChecksum)} but the table at byte ${tableOffset} hashes to ${hex0x(tsum)}`);
    // 8. every entry
    const tableEnd = tableOffset + tableBytes;
    const tdv = new DataView(table.buffer, table.byteOffset, table.byteLength);
    const raws: RawEntry[] = [];
    const seen = new Map<string, number>();
    for (let i = 0; i < sectionCount; ++i) {
      const e = readRawEntry(tdv, i * entrySize); // a newer minor's extra entry bytes are skipped
      const where = describe(e, i, tableOffset + BigInt(i * entrySize), e.offset);
      const why = checkEntryShape(e);
      if (why) throw corrupt(`${where}: ${why}`);
      if (e.codec === CODEC_ZSTD && !(requiredFeatures & FEATURE_ZSTD))
        throw corrupt(`${where}: uses zstd but the header does not require the zstd feature`);
      if (e.kind === 'ATLS' && e.params[4]! > 0 && !(requiredFeatures & FEATURE_ATLAS_GUTTER))
        throw corrupt(`${where}: has a gutter but the header does not require the atlas-gutter feature`);
      if (e.kind === 'TILE' && e.params[4] === TILING_OBLIQUE && !(requiredFeatures & FEATURE_OBLIQUE_TILING))
        throw corrupt(`${where}: is oblique but the header does not require the oblique-tiling feature`);
      if (e.kind === 'SVOL' && e.params[0] !== 0 && !(requiredFeatures & FEATURE_VOLUME_OFFSET))
        throw corrupt(`${where}: has a value offset but the header does not require the volume-offset feature`);
      if (e.kind === 'SVOL' && volumeGradientsDerived(e.params) && !(requiredFeatures & FEATURE_DERIVED_GRADIENTS))
        throw corrupt(`${where}: derives its gradients but the header does not require the derived-gradients feature`);
      if (e.kind === 'TILE' && e.params[5] === TILING_METRIC_SPACE && !(requiredFeatures & FEATURE_METRIC_LOOKUP))
        throw corrupt(`${where}: has a metric lookup but the header does not require the metric-lookup feature`);
      if (e.offset % SECTION_ALIGNMENT) throw corrupt(`${where}: offset is not a multiple of ${SECTION_ALIGNMENT}`);
      if (e.offset < BigInt(headerSize)) throw corrupt(`${where}: overlaps the header`);
      if (e.offset > fileSize || e.storedSize > fileSize - e.offset)
        throw corrupt(`${where}: ${e.storedSize} stored bytes run past the end of the file at byte ${fileSize}`);
      if (e.storedSize > 0n && e.offset < tableEnd && tableOffset < e.offset + e.storedSize)
        throw corrupt(`${where}: overlaps the section table at byte ${tableOffset}`);
      const key = `${e.kindCode}/${e.id}`;
      const earlier = seen.get(key);
      if (earlier !== undefined) throw corrupt(`${where}: same kind and id as section ${earlier}`);
      seen.set(key, i);
      raws.push(e);
    }
    // ...not overlapping another section
    const order = raws.map((_, i) => i);
    order.sort((a, b) => (raws[a]!.offset < raws[b]!.offset ? -1 : raws[a]!.offset > raws[b]!.offset ? 1 : a - b));
    let prev: RawEntry | null = null;
    let prevIndex = 0;
    for (const i of order) {
      const e = raws[i]!;
      if (e.storedSize === 0n) continue;
      if (prev && prev.offset + prev.storedSize > e.offset)
        throw corrupt(`${describe(e, i, tableOffset + BigInt(i * entrySize), e.offset)}: overlaps section ${prevIndex} (${prev.kind} id ${prev.id}, bytes ${prev.offset}..${prev.offset + prev.storedSize})`);
      prev = e;
      prevIndex = i;
    }
    return new Pack(name, bytes, {
      versionMajor, versionMinor, headerSize, entrySize, fileSize: n, tableOffset: tableAt, sectionCount,
      requiredFeatures, optionalFeatures, headerChecksum: storedHeaderChecksum, tableChecksum,
      entries: raws.map((r, i) => toEntry(r, i)),
    });
  }

  /** The section (kind, id); id 0 is the primary one. */
  find(kind: string, id = 0): SectionEntry | undefined {
    return this.entries.find((e) => e.kind === kind && e.id === id);
  }

  /** Every section of a kind. */
  findAll(kind: string): SectionEntry[] {
    return this.entries.filter((e) => e.kind === kind);
  }

  /** "section 3 (LABL id 0, table entry at byte 1216, data at byte 4096)": how messages name a section. */
  describe(e: SectionEntry): string {
    const i = this.entries.indexOf(e);
    const index = i >= 0 ? i : this.entries.findIndex((x) => sameEntry(x, e));
    if (index < 0) return `section (${e.kind} id ${e.id}, not in this pack)`;
    return describe(e, index, this.tableOffset + index * this.entrySize, e.offset);
  }

  /** The stored bytes of `e` (a subarray of `bytes`, no copy). */
  stored(e: SectionEntry): Uint8Array {
    if (!(e.offset >= 0 && e.storedSize >= 0 && e.offset <= this.bytes.length && e.storedSize <= this.bytes.length - e.offset))
      throw corrupt(`${this.describe(e)}: stored bytes run past the end of the file`);
    return this.bytes.subarray(e.offset, e.offset + e.storedSize);
  }

  private readonly verified = new Set<number>();           // entry indexes whose checksum held
  private readonly decodedAhead = new Map<number, Uint8Array>();  // by decodeAhead, until taken by decode

  /**
   * Verifies and decodes `e` now, for a later decode() to take: a download decodes each section
   * as it arrives, while the next ones are still on their way.
   */
  decodeAhead(e: SectionEntry): void {
    if (this.decodedAhead.has(e.index) || e.codec !== CODEC_ZSTD) return;
    this.decodedAhead.set(e.index, this.decode(e));
  }

  /** xxHash64 of the stored bytes against the entry's checksum. */
  verify(e: SectionEntry): void {
    if (this.entries[e.index] === e && this.verified.has(e.index)) return;
    const h = xxh64(this.stored(e));
    if (h !== e.checksum)
      throw new PackError('checksum_mismatch', `${this.describe(e)}: checksum is ${hex0x(e.checksum)} but the stored bytes hash to ${hex0x(h)}`);
    if (this.entries[e.index] === e) this.verified.add(e.index);
  }

  /** Every section's checksum, in table order. */
  verifyAll(): void {
    for (const e of this.entries) this.verify(e);
  }

  /**
   * The decoded payload: verified first (unless opts.verify is false), then the stored view
   * (codec none; may be unaligned) or a new buffer of exactly rawSize bytes (zstd).
   */
  decode(e: SectionEntry, opts: { verify?: boolean } = {}): Uint8Array {
    const ahead = this.entries[e.index] === e ? this.decodedAhead.get(e.index) : undefined;
    if (ahead) {
      this.decodedAhead.delete(e.index);  // handed over once: the scene owns it now
      return ahead;
    }
    const name = this.describe(e);
    const stored = this.stored(e);
    if (opts.verify ?? true) this.verify(e);
    if (e.codec === CODEC_NONE) {
      if (e.rawSize !== e.storedSize) throw corrupt(`${name}: codec none but raw_size != stored_size`);
      return stored;
    }
    if (e.codec !== CODEC_ZSTD) throw corrupt(`${name}: unknown codec ${e.codec}`);
    return decodeZstd(stored, e.rawSizeBig, name);
  }

  /** The FourCC code of a kind name ("SVOL" -> 0x4c4f5653). */
  static kindCode(kind: string): number {
    return fourccCode(kind);
  }
}

function sameEntry(a: SectionEntry, b: SectionEntry): boolean {
  return a.kindCode === b.kindCode && a.id === b.id && a.offset === b.offset && a.storedSize === b.storedSize &&
    a.rawSize === b.rawSize && a.checksum === b.checksum && a.codec === b.codec;
}
