// RGBA image helpers for the browser tests and bench: PNG in and out (pngjs), and the figures the
// tests compare by (mean absolute difference over RGB, share of pixels with every channel close).
import fs from 'node:fs';
import pngjs from 'pngjs';

const { PNG } = pngjs;

export function readPng(file) {
  const png = PNG.sync.read(fs.readFileSync(file));
  return { width: png.width, height: png.height, data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
}

export function decodePng(buffer) {
  const png = PNG.sync.read(buffer);
  return { width: png.width, height: png.height, data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
}

export function writePng(file, { width, height, data }) {
  const png = new PNG({ width, height });
  png.data = Buffer.from(data.buffer, data.byteOffset, data.length);
  fs.writeFileSync(file, PNG.sync.write(png));
}

// a, b: RGBA images of the same size. Returns { mean (0..255, over R, G and B of every pixel),
// within (fraction of pixels whose R, G and B are all within `tolerance`), max (largest channel
// difference) }.
export function compare(a, b, tolerance = 16) {
  if (a.width !== b.width || a.height !== b.height) throw new Error(`sizes differ: ${a.width}x${a.height} vs ${b.width}x${b.height}`);
  const n = a.width * a.height;
  let sum = 0;
  let close = 0;
  let max = 0;
  for (let i = 0; i < n; ++i) {
    const o = i * 4;
    const dr = Math.abs(a.data[o] - b.data[o]);
    const dg = Math.abs(a.data[o + 1] - b.data[o + 1]);
    const db = Math.abs(a.data[o + 2] - b.data[o + 2]);
    sum += dr + dg + db;
    const m = Math.max(dr, dg, db);
    if (m <= tolerance) ++close;
    if (m > max) max = m;
  }
  return { mean: sum / (3 * n), within: close / n, max };
}

// Largest RGB channel difference of pixel i between two images.
export function pixelDiff(a, b, i) {
  const o = i * 4;
  return Math.max(Math.abs(a.data[o] - b.data[o]), Math.abs(a.data[o + 1] - b.data[o + 1]), Math.abs(a.data[o + 2] - b.data[o + 2]));
}

// |a - b| per channel, times 4, opaque: what to look at when a comparison fails.
export function diffImage(a, b) {
  const data = new Uint8Array(a.width * a.height * 4);
  for (let i = 0; i < a.width * a.height; ++i) {
    for (let c = 0; c < 3; ++c) data[i * 4 + c] = Math.min(255, 4 * Math.abs(a.data[i * 4 + c] - b.data[i * 4 + c]));
    data[i * 4 + 3] = 255;
  }
  return { width: a.width, height: a.height, data };
}
