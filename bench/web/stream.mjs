// Open to first slice over a slow network: the web player in headless Chromium, the pack served at
// a fixed rate, laid out as the writer lays it out now (the table first, MASK and META last) and as
// packs were laid out before (sections in table order, the table last), both in the same run.
//
//   node bench/web/stream.mjs [--pack PACK] [--rate MB_PER_S] [--runs N] [--webgl swiftshader|llvmpipe]
//
// Prints per layout: the share of the file a first slice needs, the first frame and the last byte
// (ms from navigation start, medians of N fresh tabs after one warm-up), and their difference.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const { startServer } = await import(path.join(repo, 'web/serve.mjs'));
const { launchChromium, openPlayer, playerUrl } = await import(path.join(repo, 'web/test/browser/chromium.mjs'));
const { default: xxhash } = await import(path.join(repo, 'web/node_modules/xxhash-wasm/esm/xxhash-wasm.js'));

const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const pack = path.resolve(opt('--pack', process.env.LIMNER_BRAIN_PACK || path.join(repo, 'out/brain.limner')));
const rate = Number(opt('--rate', 4)) * 1e6;
const runs = Math.max(1, Number(opt('--runs', 3)));
const webgl = opt('--webgl', 'swiftshader');
const dist = path.join(repo, 'web/dist');
for (const [what, p] of [['the pack (--pack)', pack], ['web/dist (cd web && npm ci && npm run build)', path.join(dist, 'index.html')]])
  if (!fs.existsSync(p)) throw new Error(`missing ${what}: ${p}`);

// The same sections, placed as before: in table order after the header, then the table.
const { h64Raw } = await xxhash();
function tableLast(b) {
  const tableAt = Number(b.readBigUInt64LE(32)), count = b.readUInt32LE(40), entrySize = b.readUInt32LE(20), headerSize = b.readUInt32LE(16);
  const table = Buffer.from(b.subarray(tableAt, tableAt + count * entrySize));
  const parts = [];
  let at = headerSize;
  for (let i = 0; i < count; ++i) {
    const e = i * entrySize;
    const offset = Number(table.readBigUInt64LE(e + 16)), stored = Number(table.readBigUInt64LE(e + 24));
    at = Math.ceil(at / 64) * 64;
    table.writeBigUInt64LE(BigInt(at), e + 16);
    parts.push([at, b.subarray(offset, offset + stored)]);
    at += stored;
  }
  const newTableAt = Math.ceil(at / 64) * 64;
  const out = Buffer.alloc(newTableAt + table.length);
  b.copy(out, 0, 0, headerSize);
  for (const [o, bytes] of parts) bytes.copy(out, o);
  table.copy(out, newTableAt);
  out.writeBigUInt64LE(BigInt(out.length), 24);
  out.writeBigUInt64LE(BigInt(newTableAt), 32);
  out.writeBigUInt64LE(h64Raw(new Uint8Array(table), 0n), 64);
  out.writeBigUInt64LE(h64Raw(new Uint8Array(out.subarray(0, 120)), 0n), 120);
  return out;
}

function drawnShare(b) {
  const tableAt = Number(b.readBigUInt64LE(32)), count = b.readUInt32LE(40), entrySize = b.readUInt32LE(20);
  let end = tableAt + count * entrySize;
  for (let i = 0; i < count; ++i) {
    const e = tableAt + i * entrySize;
    if (!['MASK', 'META'].includes(b.toString('latin1', e, e + 4)))
      end = Math.max(end, Number(b.readBigUInt64LE(e + 16)) + Number(b.readBigUInt64LE(e + 24)));
  }
  return end / b.length;
}

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'limner-stream-'));
const original = fs.readFileSync(pack);
const layouts = { 'table first (now)': original, 'table last (before)': tableLast(original) };
const files = {};
for (const [i, [label, bytes]] of Object.entries(layouts).entries()) {
  files[label] = `layout${i}.limner`;
  fs.writeFileSync(path.join(dir, files[label]), bytes);
}
const server = await startServer({ dist, packs: [dir], rate });
const browser = await launchChromium({ origin: server.url.replace(/\/$/, ''), webgl });
const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
const samples = Object.fromEntries(Object.keys(layouts).map((label) => [label, { first: [], whole: [] }]));
try {
  // The layouts alternate tab by tab, so that neither gets a warmer browser; run 0 warms up.
  for (let r = 0; r <= runs; ++r) {
    for (const label of Object.keys(layouts)) {
      const page = await browser.newPage({ width: 512, height: 512 });
      const url = playerUrl(server.url, [['pack', `packs/${files[label]}`], ['mode', 'slice'], ['size', '512x512'], ['ui', '0']]);
      const res = await openPlayer(page, url, { timeout: 600000 });
      if (!res.ready) throw new Error(`${label}: ${res.title}`);
      await page.waitForFunction(() => window.limner.stats().wholeMs > 0, null, { timeout: 600000 });
      const s = await page.evaluate(() => window.limner.stats());
      if (r > 0) samples[label].first.push(s.firstFrameMs), samples[label].whole.push(s.wholeMs);
      await page.close();
    }
  }
} finally {
  await browser.close();
  await server.close();
  fs.rmSync(dir, { recursive: true, force: true });
}
console.log(`${path.basename(pack)}, ${(original.length / 1e6).toFixed(1)} MB served at ${(rate / 1e6).toFixed(1)} MB/s; Chromium (${webgl}); slice 512x512; medians of ${runs} tabs`);
console.log('| layout | bytes before the first slice can be drawn | first slice (ms) | whole file in and checked (ms) | first slice - whole file (ms) |');
console.log('|---|---:|---:|---:|---:|');
for (const [label, bytes] of Object.entries(layouts)) {
  const first = median(samples[label].first), whole = median(samples[label].whole);
  console.log(`| ${label} | ${(100 * drawnShare(bytes)).toFixed(0)}% | ${first.toFixed(0)} | ${whole.toFixed(0)} | ${(first - whole).toFixed(0)} |`);
}
