// Empty-space skip distances over the pack's brick grid (the web twin of
// runtime/src/precompute.cpp compute_skip_distances): 0 = the brick may contribute; d >= 1 =
// every brick within Chebyshev distance d - 1 contributes nothing (capped at 255).
import type { Scene } from '../scene';
import { kValueLutSize } from '../scene';

export interface ObjectActivity { active: boolean; table: number }

export function computeSkipDistances(s: Scene, valueLut: Uint8Array, activity: ObjectActivity[]): Uint8Array {
  const { entries: N, gradientBins: G, tables: T, values: tf } = s.tf;
  const b = s.bricks;
  // Max over gradient bins per (table, entry): a 2D table is judged by its best gradient.
  const entryMax = new Float32Array(T * N);
  for (let t = 0; t < T; ++t)
    for (let g = 0; g < G; ++g)
      for (let n = 0; n < N; ++n) entryMax[t * N + n] = Math.max(entryMax[t * N + n], tf[(t * G + g) * N + n]);
  const tfNonZero = (table: number, vmin: number, vmax: number) => {
    const scale = (N - 1) / 65535;
    const lo = Math.max(0, Math.floor(vmin * scale) - 1);
    const hi = Math.min(N - 1, Math.ceil(vmax * scale) + 1);
    for (let n = lo; n <= hi; ++n) if (entryMax[table * N + n] > 0) return true;
    return false;
  };
  // Runs of the value -> object table: [first, last, object index + 1].
  const runs: [number, number, number][] = [];
  if (s.hasValueObjects)
    for (let n = 0; n < kValueLutSize; ++n) {
      const o = valueLut[n];
      if (o === 0) continue;
      const last = runs[runs.length - 1];
      if (last && last[2] === o && last[1] + 1 === n) last[1] = n;
      else runs.push([n, n, o]);
    }

  const [X, Y, Z] = b.dims;
  const count = X * Y * Z;
  const kFar = 255;
  const dist = new Uint8Array(count).fill(kFar);
  for (let i = 0; i < count; ++i) {
    const vmin = b.ranges[2 * i], vmax = b.ranges[2 * i + 1];
    let active = false;
    const consider = (objectPlusOne: number) => {
      const a = activity[objectPlusOne - 1];
      if (a.active && tfNonZero(a.table, vmin, vmax)) active = true;
    };
    for (let k = b.offsets[i]; k < b.offsets[i + 1] && !active; ++k) consider(b.objects[k]);
    if (!active && runs.length) {
      const lo = Math.floor((vmin * kValueLutSize) / 65536);
      const hi = Math.min(kValueLutSize - 1, Math.floor((vmax * kValueLutSize) / 65536) + 1);
      const lo2 = lo > 0 ? lo - 1 : 0;
      for (const [first, last, o] of runs)
        if (last >= lo2 && first <= hi) {
          consider(o);
          if (active) break;
        }
    }
    if (active) dist[i] = 0;
  }
  // Two-pass chamfer with unit weights over the 26-neighbourhood: exact Chebyshev distance.
  const relax = (x: number, y: number, z: number, sign: number) => {
    const at = (z * Y + y) * X + x;
    let d = dist[at];
    for (let dz = -1; dz <= 1; ++dz)
      for (let dy = -1; dy <= 1; ++dy)
        for (let dx = -1; dx <= 1; ++dx) {
          const order = dz * 9 + dy * 3 + dx;
          if (order === 0 || (order < 0) !== (sign < 0)) continue;
          const nx = x + dx, ny = y + dy, nz = z + dz;
          if (nx < 0 || ny < 0 || nz < 0 || nx >= X || ny >= Y || nz >= Z) continue;
          const nd = dist[(nz * Y + ny) * X + nx];
          if (nd < kFar && nd + 1 < d) d = nd + 1;
        }
    dist[at] = d;
  };
  for (let z = 0; z < Z; ++z) for (let y = 0; y < Y; ++y) for (let x = 0; x < X; ++x) relax(x, y, z, -1);
  for (let z = Z - 1; z >= 0; --z) for (let y = Y - 1; y >= 0; --y) for (let x = X - 1; x >= 0; --x) relax(x, y, z, +1);
  return dist;
}
