// Shared pieces of the section views (format/src/pack_view_common.cpp).
import { corrupt, PackError } from './errors';
import type { Pack, SectionEntry } from './reader';

export interface ViewOptions {
  verify?: boolean; // xxHash64 of the stored bytes before decoding (default true)
}

// ---- shared pieces (pack_view_common.cpp) ----

/** "OBJS section (data at byte 4096)" */
export function viewName(e: SectionEntry): string {
  return `${e.kind} section (data at byte ${e.offset})`;
}
export function viewError(e: SectionEntry, what: string): PackError {
  return corrupt(`${viewName(e)}: ${what}`);
}
export function notFound(kind: string): PackError {
  return new PackError('not_found', `pack has no ${kind} section`);
}
export function readViewSection(p: Pack, e: SectionEntry, opts: ViewOptions | undefined): Uint8Array {
  const data = p.decode(e, { verify: opts?.verify ?? true });
  if (data.length !== e.rawSize) throw viewError(e, `decoded ${data.length} bytes, raw_size is ${e.rawSizeBig}`);
  return data;
}

type TypedCtor<T> = { new (buffer: ArrayBufferLike, byteOffset: number, length: number): T; new (length: number): T; BYTES_PER_ELEMENT: number };
/** `bytes` as a typed array: in place when aligned, else copied. */
export function typed<T extends Uint16Array | Uint32Array | Float32Array>(bytes: Uint8Array, ctor: TypedCtor<T>): T {
  const size = ctor.BYTES_PER_ELEMENT;
  const n = Math.floor(bytes.length / size);
  if (bytes.byteOffset % size === 0) return new ctor(bytes.buffer, bytes.byteOffset, n);
  const copy = bytes.slice(0, n * size);
  return new ctor(copy.buffer, 0, n);
}

