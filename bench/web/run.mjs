// bench/web: the web player in headless Chromium (WebGL2 on SwiftShader, and on Mesa llvmpipe
// through ANGLE: the rasteriser limner-play uses) against limner-play (Mesa llvmpipe) on the same
// machine and pack: open to first frame, per-frame times of a
// turning camera (volume) and a moving plane (slice) at 512^2 and 1024^2, GPU texture bytes and
// memory. Prints a table with the web/native ratio and the issue's targets.
//
//   node bench/web/run.mjs [--pack PACK] [--frames N] [--runs N] [--webgl swiftshader|llvmpipe|both]
//   env: LIMNER_BRAIN_PACK, LIMNER_PLAY, LIMNER_BUILD (default <repo>/build/release), LIMNER_CHROMIUM
// Needs web/dist (cd web && npm ci && npm run build) and the release build's render_bench and
// first_frame (built here with cmake --build when missing).
import { execFile, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';

const run = promisify(execFile);
const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const { startServer } = await import(path.join(repo, 'web/serve.mjs'));
const { launchChromium, openPlayer, playerUrl, chromiumArgs } = await import(path.join(repo, 'web/test/browser/chromium.mjs'));
chromiumArgs.push('--js-flags=--expose-gc');  // the JS heap is read after a full collection: what the page keeps

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : dflt;
};
const build = path.resolve(process.env.LIMNER_BUILD || path.join(repo, 'build/release'));
const pack = path.resolve(opt('--pack', process.env.LIMNER_BRAIN_PACK || path.join(repo, 'out/brain.limner')));
const play = process.env.LIMNER_PLAY || path.join(build, 'runtime/limner-play');
const frames = Math.max(2, Number(opt('--frames', 8)));
const runs = Math.max(1, Number(opt('--runs', 3)));
const backs = opt('--webgl', 'both') === 'both' ? ['swiftshader', 'llvmpipe'] : [opt('--webgl')];
const dist = path.resolve(process.env.LIMNER_WEB_DIST || path.join(repo, 'web/dist'));
const env = { ...process.env, LIBGL_ALWAYS_SOFTWARE: '1' };
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const log = (line) => process.stderr.write(`bench/web: ${line}\n`);

for (const [what, p] of [
  ['web/dist (cd web && npm ci && npm run build)', path.join(dist, 'index.html')],
  ['the pack (--pack or LIMNER_BRAIN_PACK; scripts/demo bakes out/brain.limner)', pack],
  ['limner-play (LIMNER_PLAY)', play],
]) {
  if (!fs.existsSync(p)) {
    console.error(`bench/web: missing ${what}: ${p}`);
    process.exit(1);
  }
}
const renderBench = path.join(build, 'bench/render/render_bench');
const firstFrame = path.join(build, 'bench/first_frame/first_frame');
if (!fs.existsSync(renderBench) || !fs.existsSync(firstFrame)) {
  log('building render_bench and first_frame');
  execFileSync('cmake', ['--build', build, '-j', '2', '--target', 'render_bench', 'first_frame'], { stdio: 'inherit' });
}

// ---- web ----
const server = await startServer({ dist, packs: [pack] });
const name = encodeURIComponent(path.basename(pack));
const webs = {};
for (const webgl of backs) webs[webgl] = await measureWeb(webgl);
await server.close();

async function measureWeb(webgl) {
const browser = await launchChromium({ origin: server.url.replace(/\/$/, ''), webgl });
const web = { first: { slice: [], volume: [] }, cold: null, load: [], frames: {}, fastest: {}, phases: null, texture: null, heap: null, device: '' };
try {
  // Open to first frame: a fresh tab each time, 512x512; the first tab of a fresh browser is "cold".
  for (let r = 0; r <= runs; ++r) {
    for (const mode of ['volume', 'slice']) {
      const page = await browser.newPage({ width: 512, height: 512 });
      const res = await openPlayer(page, playerUrl(server.url, [['pack', `packs/${name}`], ['mode', mode], ['size', '512x512'], ['ui', '0']]));
      if (!res.ready) throw new Error(`${mode}: ${res.title}`);
      await page.evaluate(() => { window.gc?.(); window.gc?.(); });  // a task of its own: array buffers are freed after it
      const s = await page.evaluate(() => window.limner.stats());
      if (r === 0 && mode === 'volume') web.cold = s.firstFrameMs;
      else web.first[mode].push(s.firstFrameMs);
      web.load.push(s.loadMs);
      web.texture = s.textureBytes;
      if (mode === 'volume') [web.heap, web.phases] = [s.jsHeapBytes, s.phases ?? null];
      if (!web.device)
        web.device = await page.evaluate(() => {
          const gl = document.createElement('canvas').getContext('webgl2');
          const e = gl && gl.getExtension('WEBGL_debug_renderer_info');
          return e ? gl.getParameter(e.UNMASKED_RENDERER_WEBGL) : 'WebGL2';
        });
      await page.close();
    }
  }
  log(`web (${webgl}) first frames done (cold ${web.cold.toFixed(0)} ms)`);
  // Per-frame times on one page: renderTimed waits for each frame (gl.finish + a 1-pixel read).
  const page = await browser.newPage({ width: 1024, height: 1024 });
  const res = await openPlayer(page, playerUrl(server.url, [['pack', `packs/${name}`], ['mode', 'volume'], ['size', '512x512'], ['ui', '0']]));
  if (!res.ready) throw new Error(res.title);
  if (web.heap == null) {
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Performance.enable');
    const { metrics } = await cdp.send('Performance.getMetrics');
    web.heap = metrics.find((m) => m.name === 'JSHeapUsedSize')?.value ?? null;
  }
  for (const size of [512, 1024]) {
    for (const mode of ['slice', 'volume']) {
      const n = mode === 'slice' ? frames * 3 : frames;  // as render_bench: 3x the frames for slices
      const ms = await page.evaluate(([n, mode, size]) => window.limner.renderTimed(n, { turn: true, mode, size: [size, size] }), [n + 1, mode, size]);
      const kept = Array.from(ms).slice(1);  // the first frame at a new size warms up
      web.frames[`${mode}:${size}`] = median(kept);
      web.fastest[`${mode}:${size}`] = Math.min(...kept);
      log(`web (${webgl}) ${mode} ${size}: ${web.frames[`${mode}:${size}`].toFixed(1)} ms/frame`);
    }
  }
  await page.close();
} finally {
  await browser.close();
}
return web;
}

// ---- native ----
const nat = { first: {}, process: {}, frames: {}, texture: null, rss: null, device: '' };
for (const mode of ['slice', 'volume']) {
  const child = async () => Number((await run(firstFrame, ['--child', mode, pack, 'after'], { env })).stdout.trim().split(/\s+/)[0]) * 1000;
  await child();  // prime Mesa's and Limner's shader caches, as the warm browser tabs are
  const t = [];
  for (let r = 0; r < runs; ++r) t.push(await child());
  nat.first[mode] = median(t);
  const w = [];
  for (let r = 0; r < runs; ++r) {
    const t0 = performance.now();
    await run(play, ['render', pack, '--mode', mode, '--size', '512x512', '--out', path.join(os.tmpdir(), `bench_web_${process.pid}.png`), '--quiet'], { env });
    w.push(performance.now() - t0);
  }
  nat.process[mode] = median(w);
}
fs.rmSync(path.join(os.tmpdir(), `bench_web_${process.pid}.png`), { force: true });
// Peak resident memory of one limner-play render (volume 512^2): the native peer of the JS heap.
nat.rss =
  Number(
    execFileSync(
      'python3',
      ['-c', 'import resource,subprocess,sys; subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)',
        play, 'render', pack, '--mode', 'volume', '--size', '512x512', '--out', '/dev/null', '--quiet'],
      { env, encoding: 'utf8' },
    ).trim(),
  ) * 1024;
log('native first frames done; render_bench');
const rb = (await run(renderBench, ['--brain', pack, '--engine', '/nonexistent', '--no-peers', '--speedup-sizes', '0', '--sizes', '512,1024', '--frames', String(frames)], { env, maxBuffer: 16 << 20 })).stdout;
nat.device = (/render_bench on (.*?) \(context/.exec(rb) ?? [])[1] ?? '';
for (const m of rb.matchAll(/^\| brain \| (slice|volume) \| (\d+)x\d+ \| ([\d.]+) \|/gm)) nat.frames[`${m[1]}:${m[2]}`] = Number(m[3]) * 1000;
const mem = /\| volume \| gradients[^\n]*\n[^\n]*\n\|([^\n]*)\|/.exec(rb);
if (mem) nat.texture = Number(mem[1].split('|').map((x) => x.trim()).at(-1)) * 1024 * 1024;
const inProcess = /open to first frame \(volume 512x512\): ([\d.]+) s/.exec(rb);

// ---- table ----
const f = (x, d = 1) => (x == null || Number.isNaN(x) ? 'n/a' : x.toFixed(d));
const mib = (b) => (b == null ? null : b / (1024 * 1024));
const ratio = (a, b) => (a == null || b == null || !b ? 'n/a' : (a / b).toFixed(2));
const W = (fn) => backs.map((k) => fn(webs[k]));
const rows = [
  ['open to first frame, volume 512², cold browser (ms)', W((w) => w.cold), null],
  ['open to first frame, volume 512² (ms)', W((w) => median(w.first.volume)), nat.first.volume],
  ['open to first frame, slice 512² (ms)', W((w) => median(w.first.slice)), nat.first.slice],
  ['  native whole process, volume 512² to PNG (ms)', W(() => null), nat.process.volume],
  ['  native whole process, slice 512² to PNG (ms)', W(() => null), nat.process.slice],
  ['  web pack download + decode (loadMs, median)', W((w) => median(w.load)), null],
  ['slice 512², ms/frame (moving plane)', W((w) => w.frames['slice:512']), nat.frames['slice:512']],
  ['slice 1024², ms/frame', W((w) => w.frames['slice:1024']), nat.frames['slice:1024']],
  ['volume 512², ms/frame (turning camera)', W((w) => w.frames['volume:512']), nat.frames['volume:512']],
  ['volume 1024², ms/frame', W((w) => w.frames['volume:1024']), nat.frames['volume:1024']],
  ['GPU texture memory (MiB)', W((w) => mib(w.texture)), mib(nat.texture)],
  ['JS heap (web) / peak RSS of limner-play render (native) (MiB)', W((w) => mib(w.heap)), mib(nat.rss)],
];
console.log(`bench/web: ${path.basename(pack)} (${(fs.statSync(pack).size / 1e6).toFixed(1)} MB) on ${os.cpus().length} cores, ${os.cpus()[0]?.model ?? ''}`);
const version = execFileSync(process.env.LIMNER_CHROMIUM || '/usr/bin/chromium', ['--version'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim().replace(/^Chromium (\S+).*/, '$1');
for (const k of backs) console.log(`web (${k}): Chromium ${version} headless, ${webs[k].device}`);
console.log(`native: limner-play, ${nat.device}`);
console.log(`first frame: web = stats().firstFrameMs (navigation start to the first complete frame, warm tabs: median of ${runs} after a cold one); native = first_frame --child (open, upload, first frame; caches primed; median of ${runs})`);
console.log(`frames: web = median of window.limner.renderTimed(N) after one warm-up frame; native = render_bench (mean of N, glFinish each); N = ${frames} volume, ${frames * 3} slice\n`);
console.log(`| measure | ${backs.map((k) => `web ${k}`).join(' | ')} | native | ${backs.map((k) => `${k}/native`).join(' | ')} |`);
console.log(`|---|${backs.map(() => '---:|').join('')}---:|${backs.map(() => '---:|').join('')}`);
for (const [what, w, n] of rows) console.log(`| ${what} | ${w.map((x) => f(x)).join(' | ')} | ${f(n)} | ${w.map((x) => ratio(x, n)).join(' | ')} |`);
for (const k of backs) {
  const ph = webs[k].phases;
  if (ph) console.log(`\nweb (${k}) first-frame phases of the last volume tab (stats().phases, ms): ${Object.entries(ph).map(([a, v]) => `${a} ${v.toFixed(0)}`).join(', ')}`);
}
if (inProcess) console.log(`\n(render_bench's own open to first frame, volume 512², in one process: ${(Number(inProcess[1]) * 1000).toFixed(0)} ms)`);
console.log('\ntargets:');
for (const k of backs) {
  const w = webs[k];
  const firstOk = median(w.first.volume) <= 1500 && median(w.first.slice) <= 1500;
  const v512 = w.frames['volume:512'] / nat.frames['volume:512'];
  const v1024 = w.frames['volume:1024'] / nat.frames['volume:1024'];
  console.log(`  ${k}: first frame <= 1500 ms (warm tab): slice ${f(median(w.first.slice), 0)} ms, volume ${f(median(w.first.volume), 0)} ms: ${firstOk ? 'met' : 'NOT MET'}` +
    ` (cold browser: ${f(w.cold, 0)} ms${w.cold <= 1500 ? '' : ', over'})`);
  console.log(`  ${k}: volume frames within 2x native: 512² ${f(v512, 2)}x, 1024² ${f(v1024, 2)}x: ${v512 <= 2 && v1024 <= 2 ? 'met' : 'NOT MET'}${k === 'llvmpipe' ? ' (the same rasteriser as native)' : ''}`);
}
let load = '';
try {
  load = fs.readFileSync('/proc/loadavg', 'utf8').split(' ')[0];
} catch {}
if (load) console.log(`\nload average ${load} (other processes share these cores: times are upper bounds)`);
