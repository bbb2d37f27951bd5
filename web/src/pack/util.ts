// Small shared pieces: FourCC names, hex and number formatting as the C++ reader prints them,
// xxHash64 (xxhash-wasm, initialised once).
import xxhash from 'xxhash-wasm';
import type { XXHashAPI } from 'xxhash-wasm';

let hasherPromise: Promise<XXHashAPI> | null = null;
let hasher: XXHashAPI | null = null;

/** Initialises xxhash-wasm once; later calls return the same promise. */
export function initHasher(): Promise<XXHashAPI> {
  if (!hasherPromise)
    hasherPromise = xxhash().then((h) => {
      hasher = h;
      return h;
    });
  return hasherPromise;
}

/** xxHash64, seed 0. Only after initHasher() resolved (Pack.open awaits it). */
export function xxh64(bytes: Uint8Array): bigint {
  if (!hasher) throw new Error('xxhash-wasm is not initialised (open a Pack first)');
  return hasher.h64Raw(bytes, 0n);
}

export function fourccCode(kind: string): number {
  if (kind.length !== 4) throw new Error(`FourCC "${kind}" must have 4 characters`);
  let v = 0;
  for (let i = 0; i < 4; ++i) v |= (kind.charCodeAt(i) & 0xff) << (8 * i);
  return v >>> 0;
}

/** fourcc_string(): printable bytes as they are, others as \xHH (first character in the lowest byte). */
export function fourccString(code: number): string {
  let s = '';
  for (let i = 0; i < 4; ++i) {
    const c = (code >>> (8 * i)) & 0xff;
    if (c >= 0x20 && c < 0x7f) s += String.fromCharCode(c);
    else s += '\\x' + c.toString(16).toUpperCase().padStart(2, '0');
  }
  return s;
}

/** "0x%016llx" */
export function hex0x(v: bigint): string {
  return '0x' + hex64(v);
}
/** "%016" PRIx64 */
export function hex64(v: bigint): string {
  return BigInt.asUintN(64, v).toString(16).padStart(16, '0');
}

/** std::to_string(float): "%f". */
export function stdFloat(x: number): string {
  if (Number.isNaN(x)) return 'nan';
  if (Object.is(x, -0)) return '-0.000000';
  if (x === Infinity) return 'inf';
  if (x === -Infinity) return '-inf';
  if (Math.abs(x) >= 1e21) {
    const i = BigInt(Math.trunc(x));
    return i.toString() + '.000000';
  }
  return x.toFixed(6);
}

export function coords(x: number | bigint, y: number | bigint, z: number | bigint): string {
  return `(${x}, ${y}, ${z})`;
}
