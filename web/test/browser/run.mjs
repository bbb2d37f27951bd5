// The web player in a real browser: Debian's Chromium, headless, WebGL2 on SwiftShader (no GPU),
// against limner-play render (Mesa llvmpipe) of the same views of the brain sample.
//
//   npm run test:browser            (in web/, after npm run build)
//   env: LIMNER_BRAIN_PACK (default <repo>/out/brain.limner), LIMNER_PLAY (default
//        <repo>/build/release/runtime/limner-play), LIMNER_CHROMIUM (default /usr/bin/chromium),
//        LIMNER_WEB_DIST (default web/dist)
//
// Thresholds: mean |web - native| over RGB <= 2/255 for slices and <= 4/255 for volumes, and 99 %
// of pixels with every channel within 16/255. On a failure the web, native and diff PNGs go to
// web/test-artifacts/ and their paths are printed. Exits non-zero on any failure.
import { execFile } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { startServer } from '../../serve.mjs';
import { launchChromium, openPlayer, playerUrl, webPixels } from './chromium.mjs';
import { compare, decodePng, diffImage, pixelDiff, readPng, writePng } from './images.mjs';

const run = promisify(execFile);
const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = path.resolve(here, '../..');
const repo = path.resolve(webDir, '..');
const dist = path.resolve(process.env.LIMNER_WEB_DIST || path.join(webDir, 'dist'));
const play = process.env.LIMNER_PLAY || path.join(repo, 'build/release/runtime/limner-play');
const brain = path.resolve(process.env.LIMNER_BRAIN_PACK || path.join(repo, 'out/brain.limner'));
const artifacts = path.join(webDir, 'test-artifacts');
const SLICE = { mean: 2, within: 0.99 };
const VOLUME = { mean: 4, within: 0.99 };
const TOL = 16;

const started = Date.now();
const failures = [];
const secs = () => ((Date.now() - started) / 1000).toFixed(1).padStart(5);
const say = (line) => console.log(`[${secs()} s] ${line}`);
function fail(name, why) {
  failures.push(`${name}: ${why}`);
  say(`FAIL  ${name}: ${why}`);
}
const pass = (name, what) => say(`pass  ${name}: ${what}`);

for (const [what, p] of [
  ['the built player (cd web && npm run build)', path.join(dist, 'index.html')],
  ['limner-play (LIMNER_PLAY)', play],
  ['the brain pack (LIMNER_BRAIN_PACK; scripts/demo bakes out/brain.limner)', brain],
]) {
  if (!fs.existsSync(p)) {
    console.error(`test:browser: missing ${what}: ${p}`);
    process.exit(1);
  }
}

// ---- native renders (limner-play render on llvmpipe), two at a time, started up front ----
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'limner-browser-'));
const nativeEnv = { ...process.env, LIBGL_ALWAYS_SOFTWARE: '1' };
let slots = Math.max(1, Math.min(2, os.cpus().length));
const queue = [];
function limited(fn) {
  return new Promise((resolve, reject) => {
    const go = () => {
      --slots;
      fn().then(resolve, reject).finally(() => {
        ++slots;
        if (queue.length) queue.shift()();
      });
    };
    if (slots > 0) go();
    else queue.push(go);
  });
}
let nativeCount = 0;
const nativeCache = new Map();
// args: limner-play render options (without pack, --size, --out); resolves to an RGBA image.
function native(args, [w, h], pack = brain) {
  const key = JSON.stringify([args, w, h, pack]);
  if (!nativeCache.has(key)) {
    const out = path.join(tmp, `native_${nativeCount++}.png`);
    const p = limited(async () => {
      await run(play, ['render', pack, ...args, '--size', `${w}x${h}`, '--out', out, '--quiet'], { env: nativeEnv });
      return readPng(out);
    });
    p.catch(() => {});
    nativeCache.set(key, p);
  }
  return nativeCache.get(key);
}

const info = JSON.parse((await run(play, ['info', brain, '--json'], { maxBuffer: 64 << 20 })).stdout);
const objects = info.objects.map((o) => o.name);

// The cases that compare with native: web query parameters and the same view's limner-play options.
const S512 = [512, 512];
const compared = [
  { name: 'slice z=0.5', web: [['mode', 'slice'], ['plane', 'z=0.5']], native: ['--mode', 'slice', '--plane', 'z=0.5'], size: S512, t: SLICE },
  { name: 'volume default camera', web: [['mode', 'volume']], native: ['--mode', 'volume'], size: S512, t: VOLUME },
  {
    name: 'slice tilted plane',
    web: [['mode', 'slice'], ['plane', '90.5,108.5,90.5,0.36,0.48,0.8']],
    native: ['--mode', 'slice', '--plane', '90.5,108.5,90.5,0.36,0.48,0.8'],
    size: S512,
    t: SLICE,
  },
  {
    name: 'volume cut x>0.5, cut z>0.7',
    web: [['mode', 'volume'], ['cut', 'x>0.5'], ['cut', 'z>0.7']],
    native: ['--mode', 'volume', '--cut', 'x>0.5', '--cut', 'z>0.7'],
    size: S512,
    t: VOLUME,
  },
  {
    name: 'volume ellipsoid cutaway',
    web: [['mode', 'volume'], ['camera', '20,30'], ['cut', 'ellipsoid:0.6,0.5,0.6,0.3,0.35,0.3,0.15']],
    native: ['--mode', 'volume', '--camera', '20,30', '--cut', 'ellipsoid:0.6,0.5,0.6,0.3,0.35,0.3,0.15'],
    size: S512,
    t: VOLUME,
  },
  {
    name: 'volume camera, opacity, background, light, sample-distance',
    web: [['camera', '150,-20,0.8'], ['opacity', 'frontal=0.3'], ['background', '0.2,0.3,0.4'], ['light', '1,0,1'], ['sample-distance', '1']],
    native: ['--camera', '150,-20,0.8', '--opacity', 'frontal=0.3', '--background', '0.2,0.3,0.4', '--light', '1,0,1', '--sample-distance', '1'],
    size: S512,
    t: VOLUME,
  },
  {
    name: 'slice x=0.4 slice-view',
    web: [['mode', 'slice'], ['plane', 'x=0.4'], ['slice-view', '10,-5,1.5']],
    native: ['--mode', 'slice', '--plane', 'x=0.4', '--slice-view', '10,-5,1.5'],
    size: S512,
    t: SLICE,
  },
  {
    name: 'volume eye, target, up, fov',
    web: [['eye', '400,-150,250'], ['target', '90,100,80'], ['up', '0,0,1'], ['fov', '40']],
    native: ['--eye', '400,-150,250', '--target', '90,100,80', '--up', '0,0,1', '--fov', '40'],
    size: S512,
    t: VOLUME,
  },
  {
    name: 'slice z=0.5 300x200 (non-square)',
    web: [['mode', 'slice'], ['plane', 'z=0.5']],
    native: ['--mode', 'slice', '--plane', 'z=0.5'],
    size: [300, 200],
    t: SLICE,
  },
];
for (const c of compared) native(c.native, c.size);
// Every object hidden in turn (native), to pick the one whose hiding changes most of the view.
const hiddenNative = objects.map((name) => ({ name, volume: native(['--mode', 'volume', '--hide', name], S512) }));

// ---- server and browser ----
const packs = path.join(tmp, 'packs');
fs.mkdirSync(packs);
fs.symlinkSync(brain, path.join(packs, 'brain.limner'));
const size = fs.statSync(brain).size;
const fd = fs.openSync(brain, 'r');
const truncations = [
  ['inside the header', 100],
  ['inside the sections', Math.floor(size / 2)],
  ['inside the section table', size - 64],
];
for (const [, len] of truncations) {
  const buf = Buffer.alloc(len);
  fs.readSync(fd, buf, 0, len, 0);
  fs.writeFileSync(path.join(packs, `truncated_${len}.limner`), buf);
}
fs.closeSync(fd);
fs.writeFileSync(path.join(packs, 'notapack.limner'), 'This is a text file, not a Limner pack.\n'.repeat(200));
fs.symlinkSync(path.join(repo, 'tests/golden/golden_v1_0.limner'), path.join(packs, 'golden_v1_0.limner'));  // no GPU-ready sections

// A copy of the brain pack with a saved view (VIEW section), added by limner-play views.
const viewed = path.join(packs, 'brain_views.limner');
fs.copyFileSync(brain, viewed);
const lessonOptions = ['--mode', 'volume', '--camera', '200,15,0.9', '--hide', 'temporal', '--cut', 'x>0.6', '--opacity', 'occipital=0.5'];
await run(play, ['views', viewed, 'add', 'lesson', ...lessonOptions]);

// Real volumes of other element types from ../shared/data (PROVENANCE.md), baked here: the u16 MR
// (0.78 x 0.78 x 6.5 mm voxels: the metric texture lookup), the int16 CT (u16 with a value offset),
// and a chest CT's bytes scaled to non-integral floats (f32, which both players normalise). The u16
// path uploads R16F (SwiftShader has no EXT_texture_norm16).
const sharedData = path.resolve(repo, '../shared/data');
const bake = process.env.LIMNER_BAKE || path.join(repo, 'build/release/baker/limner-bake');
const otherPacks = [];
if (fs.existsSync(sharedData) && fs.existsSync(bake)) {
  const seg = (f) => path.join(sharedData, 'segmented', f);
  // The chest CT's bytes (raw u8) as v * 1.5 + 0.25: no integer type holds them, so SVOL is f32.
  const chestFloats = () => {
    const bytes = fs.readFileSync(path.join(sharedData, 'volumes/lidc2_ct_chest_256x256x133_u8.raw'));
    const floats = new Float32Array(bytes.length);
    for (let i = 0; i < bytes.length; ++i) floats[i] = bytes[i] * 1.5 + 0.25;
    const raw = path.join(tmp, 'chest_floats.raw');  // its sidecar chest_floats.json (the recipe is chest_f32.json)
    fs.writeFileSync(raw, new Uint8Array(floats.buffer));
    fs.writeFileSync(path.join(tmp, 'chest_floats.json'), JSON.stringify({ dims: [256, 256, 133], type: 'float32', byte_order: 'little', spacing: [1.40625, 1.40625, 2.5] }));
    return raw;
  };
  const recipes = {
    mr_u16: { volume: seg('pyradiomics_brain1_image.nrrd'), labels: seg('pyradiomics_brain1_label.nrrd'), objects: [{ name: 'lesion', label: 1, sample: { box: [100, 100, 8, 8, 8, 8] }, cube_size: 4 }] },
    ct_i16: {
      volume: seg('totalseg_abdomen_ct_122x101x30_i16.nii.gz'), labels: seg('totalseg_abdomen_ct_seg_122x101x30_u8.nii.gz'),
      objects: [['liver', 5], ['spleen', 1], ['kidney_right', 2], ['kidney_left', 3], ['aorta', 52]].map(([name, label]) => ({ name, label, sample: { box: [40, 30, 8, 8, 8, 8] }, cube_size: 4 })),
    },
    chest_f32: {
      volume: chestFloats(),
      objects: [{ name: 'tissue', value_range: [100, 383], cube_size: 8 }],  // auto: a textured box inside the range
    },
    // Unsegmented: objects by value range, found through the value -> object table.
    engine_values: {
      volume: path.join(sharedData, 'volumes/engine_ct_256x256x128_u8.nii.gz'),
      objects: [
        { name: 'housing', value_range: [90, 170], sample: { box: [60, 60, 40, 16, 16, 16] }, cube_size: 8, opacity: 0.5 },
        { name: 'dense', value_range: [170, 255], sample: { box: [60, 60, 40, 16, 16, 16] }, cube_size: 8 },
      ],
    },
  };
  for (const [name, r] of Object.entries(recipes)) {
    const recipe = path.join(tmp, `${name}.json`);
    fs.writeFileSync(recipe, JSON.stringify({ ...r, settings: { seed: 3, edges: 'none', compression: 'zstd' } }));
    await run(bake, ['bake', recipe, '--out', path.join(packs, `${name}.limner`), '--force']);
    otherPacks.push(`${name}.limner`);
  }
} else {
  say(`note  no ../shared/data or limner-bake: the u16, f32 and value-range cases are skipped`);
}
// A volume wider than the software rasterisers' MAX_3D_TEXTURE_SIZE (8300 voxels along x), and its smaller level from
// limner-bake's --max-dim 2048: the first is refused with the option named, the second opens.
const widePacks = [];
if (fs.existsSync(bake)) {
  const [X, Y, Z] = [8300, 8, 8];
  const voxels = new Uint8Array(X * Y * Z);
  for (let i = 0; i < voxels.length; ++i) voxels[i] = 40 + ((i * 7919) % 97) + ((i % X) % 64 < 32 ? 80 : 0);
  fs.writeFileSync(path.join(tmp, 'wide.raw'), voxels);
  fs.writeFileSync(path.join(tmp, 'wide.json'), JSON.stringify({ dims: [X, Y, Z], type: 'uint8', byte_order: 'little', spacing: [1, 1, 1] }));
  const recipe = path.join(tmp, 'wide_recipe.json');
  fs.writeFileSync(recipe, JSON.stringify({
    volume: path.join(tmp, 'wide.raw'),  // render_scale 64: the turned lattice of so long a volume stays small
    objects: [{ name: 'bright', value_range: [100, 255], sample: { box: [0, 0, 0, 40, 8, 8] }, cube_size: 4, render_scale: 64 }],
    settings: { seed: 3, edges: 'none' },
  }));
  await run(bake, ['bake', recipe, '--out', path.join(packs, 'wide.limner'), '--force', '--quiet']);
  await run(bake, ['bake', recipe, '--out', path.join(packs, 'wide_level.limner'), '--force', '--quiet', '--max-dim', '2048']);
  widePacks.push('wide.limner', 'wide_level.limner');
}
for (const p of otherPacks) for (const args of [['--mode', 'slice'], ['--mode', 'volume']]) native(args, S512, path.join(packs, p));
if (otherPacks.includes('engine_values.limner')) native(['--mode', 'volume', '--hide', 'housing'], S512, path.join(packs, 'engine_values.limner'));
if (otherPacks.length) native([], [640, 480], path.join(packs, 'ct_i16.limner'));
native(['--view', 'lesson'], S512, viewed);

// Streaming: the brain pack served up to the first byte of MASK or META (which no player draws;
// the writer puts them last), then held until the test releases it: with the rest, or by dropping
// the connection.
const drawnEnd = (() => {
  const b = fs.readFileSync(brain);
  const tableAt = Number(b.readBigUInt64LE(32)), count = b.readUInt32LE(40), entrySize = b.readUInt32LE(20);
  let end = b.length;
  for (let i = 0; i < count; ++i) {
    const e = tableAt + i * entrySize;
    if (['MASK', 'META'].includes(b.toString('latin1', e, e + 4))) end = Math.min(end, Number(b.readBigUInt64LE(e + 16)));
  }
  return end;
})();
const releases = {};
const hold = {};
for (const name of ['held.limner', 'held_cut.limner']) {
  fs.symlinkSync(brain, path.join(packs, name));
  hold[name] = { at: drawnEnd, release: new Promise((r) => { releases[name] = r; }) };
}

const server = await startServer({ dist, packs: [packs], hold });
const base = server.url;
const browser = await launchChromium({ origin: base.replace(/\/$/, '') });
say(`server ${base}, ${path.basename(play)} and Chromium ready; pack ${brain} (${(size / 1e6).toFixed(1)} MB)`);

function saveArtifacts(name, images) {
  fs.mkdirSync(artifacts, { recursive: true });
  const slug = name.replace(/[^a-z0-9]+/gi, '_').replace(/^_|_$/g, '');
  const paths = [];
  for (const [kind, img] of Object.entries(images)) {
    const p = path.join(artifacts, `${slug}-${kind}.png`);
    writePng(p, img);
    paths.push(p);
  }
  say(`      saved ${paths.join(' ')}`);
}

// Opens the player at size w x h with ui=0; resolves to { page, result, image } (image null unless ready).
async function openAt(params, [w, h], name, packFile = 'brain.limner') {
  const page = await browser.newPage({ width: Math.max(w, 64), height: Math.max(h, 64) });
  const url = playerUrl(base, [['pack', `packs/${packFile}`], ['size', `${w}x${h}`], ['ui', '0'], ...params]);
  const result = await openPlayer(page, url);
  result.url = url;
  if (!result.ready) {
    fail(name, `${result.title} (${url})${result.console.length ? '\n      ' + result.console.slice(-8).join('\n      ') : ''}`);
    return { page, result, image: null };
  }
  const errors = result.console.filter((l) => l.startsWith('pageerror'));
  if (errors.length) fail(name, `uncaught page errors: ${errors.join('; ')}`);
  const data = await webPixels(page);
  if (data.length !== w * h * 4) {
    fail(name, `pixels() gave ${data.length} bytes, not ${w}x${h}x4 = ${w * h * 4}`);
    return { page, result, image: null };
  }
  return { page, result, image: { width: w, height: h, data } };
}

function judge(name, web, nat, t) {
  const c = compare(web, nat, TOL);
  const what = `mean |d| ${c.mean.toFixed(2)}/255 (<= ${t.mean}), ${(100 * c.within).toFixed(2)}% within ${TOL}/255 (>= ${100 * t.within}%), max ${c.max}`;
  if (c.mean <= t.mean && c.within >= t.within) pass(name, what);
  else {
    fail(name, what);
    saveArtifacts(name, { web, native: nat, diff: diffImage(web, nat) });
  }
  return c;
}

// After input: the debounced full frame (200 ms after the last change) and two animation frames.
const settle = (page) => page.evaluate(() => new Promise((ok) => setTimeout(() => requestAnimationFrame(() => requestAnimationFrame(ok)), 400)));
// The canvas as it is once settled, at its drawing-buffer size.
async function grab(page) {
  await settle(page);
  const [width, height] = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
  return { width, height, data: await webPixels(page) };
}

const webImages = new Map();
try {
  // 1. Web against native, same views.
  for (const c of compared) {
    const { page, image } = await openAt(c.web, c.size, c.name);
    if (image) {
      webImages.set(c.name, image);
      judge(`${c.name} ${c.size[0]}x${c.size[1]}`, image, await native(c.native, c.size), c.t);
      if (c.name === 'slice z=0.5') {
        // 2. A screenshot of the canvas agrees with pixels() (no colour management, no scaling).
        const shot = decodePng(await page.screenshot({ clip: { x: 0, y: 0, width: c.size[0], height: c.size[1] } }));
        const s = compare(shot, image, 2);
        const what = `screenshot vs pixels(): mean |d| ${s.mean.toFixed(3)}/255 (<= 0.5), ${(100 * s.within).toFixed(2)}% within 2/255 (>= 99.9%), max ${s.max}`;
        if (s.mean <= 0.5 && s.within >= 0.999) pass('screenshot', what);
        else {
          fail('screenshot', what);
          saveArtifacts('screenshot', { screenshot: shot, pixels: image, diff: diffImage(shot, image) });
        }
      }
    }
    await page.close();
  }

  // 3. A hidden object leaves no trace: against native --hide, and where hiding it changes the
  // native view (region R: some channel differs by more than 32/255), the web render must not
  // look like the unhidden one.
  const plainVolume = await native(['--mode', 'volume'], S512);
  let pick = null;
  for (const h of hiddenNative) {
    const img = await h.volume;
    let n = 0;
    for (let i = 0; i < 512 * 512; ++i) if (pixelDiff(img, plainVolume, i) > 32) ++n;
    if (!pick || n > pick.n) pick = { name: h.name, n };
  }
  const hidden = pick.name;
  const region = (a, b) => {
    const r = [];
    for (let i = 0; i < a.width * a.height; ++i) if (pixelDiff(a, b, i) > 32) r.push(i);
    return r;
  };
  for (const mode of ['volume', 'slice']) {
    const plane = mode === 'slice' ? [['plane', 'z=0.5']] : [];
    const nplane = mode === 'slice' ? ['--plane', 'z=0.5'] : [];
    const name = `${mode} hide=${hidden}`;
    const natHidden = await native(['--mode', mode, ...nplane, '--hide', hidden], S512);
    const natShown = await native(['--mode', mode, ...nplane], S512);
    const { page, image } = await openAt([['mode', mode], ...plane, ['hide', hidden]], S512, name);
    await page.close();
    if (!image) continue;
    judge(`${name} 512x512 vs native --hide`, image, natHidden, mode === 'slice' ? SLICE : VOLUME);
    const webShown = webImages.get(mode === 'slice' ? 'slice z=0.5' : 'volume default camera');
    const R = region(natHidden, natShown);
    let traces = 0;
    let webChange = 0;
    let nativeChange = 0;
    for (const i of R) {
      // A trace: the web pixel is close to the unhidden native render and far from the hidden one.
      if (pixelDiff(image, natShown, i) <= TOL && pixelDiff(image, natHidden, i) > TOL) ++traces;
      if (webShown) webChange += pixelDiff(image, webShown, i);
      nativeChange += pixelDiff(natHidden, natShown, i);
    }
    const allowed = mode === 'slice' ? 0 : Math.floor(R.length * 0.001);
    const changeRatio = webShown && nativeChange ? webChange / nativeChange : 0;
    const what = `region ${R.length} px; ${traces} px still look like '${hidden}' (<= ${allowed}); web change there ${(changeRatio * 100).toFixed(1)}% of native's (>= 80%)`;
    if (R.length > 1000 && traces <= allowed && changeRatio >= 0.8) pass(`${name} leaves no trace`, what);
    else {
      fail(`${name} leaves no trace`, what + (R.length <= 1000 ? ' (region too small to judge)' : ''));
      saveArtifacts(`${name} trace`, { web: image, native_hidden: natHidden, native_shown: natShown, diff: diffImage(image, natHidden) });
    }
  }

  // 4. Broken packs: an error title naming the problem, and the message shown on the page.
  const broken = [
    ...truncations.map(([where, len]) => ({ name: `truncated ${where} (${len} bytes)`, file: `truncated_${len}.limner`, word: /truncated/i })),
    { name: 'not a pack', file: 'notapack.limner', word: /not_a_pack/ },
    { name: 'a format 1.0 pack', file: 'golden_v1_0.limner', word: /unsupported_version: pack format 1\.0 .*limner-bake upgrade/ },
    { name: 'missing URL (404)', file: 'missing.limner', word: null },
    ...(widePacks.length ? [{ name: 'a volume wider than MAX_3D_TEXTURE_SIZE', file: 'wide.limner', word: /8300x8x8 .*MAX_3D_TEXTURE_SIZE \d+; bake a smaller level with `limner-bake bake RECIPE --max-dim \d+`/ }] : []),
  ];
  for (const b of broken) {
    const page = await browser.newPage({ width: 800, height: 600 });
    const url = playerUrl(base, [['pack', `packs/${b.file}`], ['size', '256x256']]);
    const r = await openPlayer(page, url, { timeout: 60000 });
    if (r.ready || !r.title.startsWith('limner: error: ')) fail(b.name, `title '${r.title}', not 'limner: error: ...' (${url})`);
    else if (b.word && !b.word.test(r.error)) fail(b.name, `error '${r.error}' does not say ${b.word}`);
    else {
      const body = await page.evaluate(() => document.body.innerText);
      const shown = await page.getByText(r.error, { exact: false }).first().isVisible().catch(() => false);
      if (!body.includes(r.error) || !shown) {
        fail(b.name, `the message '${r.error}' is not visible on the page (body text: '${body.slice(0, 200)}')`);
        fs.mkdirSync(artifacts, { recursive: true });
        const shot = path.join(artifacts, `${b.file}-page.png`);
        await page.screenshot({ path: shot });
        say(`      saved ${shot}`);
      } else pass(b.name, `'${r.title}', shown on the page`);
    }
    await page.close();
  }

  // 4b. A streamed pack is drawn once its drawn sections are in, before MASK and META arrive, and
  // as it is drawn from the whole file; a download that then fails is reported on the page.
  {
    const params = [['mode', 'slice']];
    const whole = await openAt(params, [256, 256], 'streamed: the whole file');
    const held = await openAt(params, [256, 256], 'streamed: held before MASK', 'held.limner');
    const stats = held.image && await held.page.evaluate(() => window.limner.stats());
    if (whole.image && held.image) {
      const c = compare(held.image, whole.image, 0);
      const what = `${drawnEnd} of ${size} bytes in (${(100 * drawnEnd / size).toFixed(0)}%), wholeMs ${stats.wholeMs}; against the whole file: max |d| ${c.max}`;
      if (stats.wholeMs === 0 && c.max === 0) pass('streamed: drawn before MASK and META arrive', what);
      else fail('streamed: drawn before MASK and META arrive', what);
      releases['held.limner']('rest');
      const after = await held.page.waitForFunction(() => window.limner.stats().wholeMs > 0 || document.title !== 'limner: ready', null, { timeout: 30000 })
        .then(() => held.page.title(), () => 'timed out');
      if (after === 'limner: ready') pass('streamed: the rest arrives and checks', `title '${after}'`);
      else fail('streamed: the rest arrives and checks', `title '${after}'`);
    } else releases['held.limner']('rest');
    const cut = await openAt(params, [256, 256], 'streamed: cut after the drawn sections', 'held_cut.limner');
    if (cut.image) {
      releases['held_cut.limner']('close');
      const title = await cut.page.waitForFunction(() => document.title.startsWith('limner: error'), null, { timeout: 30000 })
        .then(() => cut.page.title(), () => cut.page.title());
      const shown = await cut.page.evaluate(() => document.body.innerText);
      const word = new RegExp(`held_cut\\.limner: the download stopped at byte ${drawnEnd} of ${size}`);
      if (word.test(title) && shown.includes(title.replace(/^limner: error:\s*/, ''))) pass('streamed: a download cut after the picture', `'${title}', shown on the page`);
      else fail('streamed: a download cut after the picture', `title '${title}' does not match ${word} or is not shown (body '${shown.slice(0, 160)}')`);
    } else releases['held_cut.limner']('close');
    for (const p of [whole.page, held.page, cut.page]) await p.close();
  }

  // 5. ui=0: only a canvas of exactly size CSS pixels at the top-left, at device pixel ratio 1.
  {
    const [w, h] = [300, 200];
    const page = await browser.newPage({ width: 640, height: 480 });
    const url = playerUrl(base, [['pack', 'packs/brain.limner'], ['mode', 'slice'], ['size', `${w}x${h}`], ['ui', '0']]);
    const r = await openPlayer(page, url);
    if (!r.ready) fail('ui=0', `${r.title} (${url})`);
    else {
      const g = await page.evaluate(() => {
        const canvases = [...document.querySelectorAll('canvas')];
        const c = canvases[0];
        const rect = c ? c.getBoundingClientRect() : null;
        const others = [...document.body.querySelectorAll('*')].filter((e) => {
          if (e === c || e.contains(c)) return false;
          const b = e.getBoundingClientRect();
          const s = getComputedStyle(e);
          return b.width > 0 && b.height > 0 && s.visibility !== 'hidden' && s.display !== 'none' && s.opacity !== '0';
        });
        return {
          canvases: canvases.length,
          rect: rect && [rect.x, rect.y, rect.width, rect.height],
          backing: c && [c.width, c.height],
          dpr: devicePixelRatio,
          others: others.map((e) => e.tagName.toLowerCase() + (e.className ? '.' + e.className : '')),
          scroll: [document.documentElement.scrollWidth, document.documentElement.scrollHeight],
        };
      });
      const ok =
        g.canvases === 1 &&
        JSON.stringify(g.rect) === JSON.stringify([0, 0, w, h]) &&
        JSON.stringify(g.backing) === JSON.stringify([w, h]) &&
        g.dpr === 1 &&
        g.others.length === 0 &&
        g.scroll[0] <= 640 &&
        g.scroll[1] <= 480;
      const what = `${g.canvases} canvas, at ${JSON.stringify(g.rect)}, backing ${JSON.stringify(g.backing)}, dpr ${g.dpr}, other visible elements ${JSON.stringify(g.others)}, page scroll size ${g.scroll}`;
      if (ok) pass('ui=0', what);
      else fail('ui=0', what);
    }
    await page.close();
  }

  // 6. With the controls (no ui=0) the page still comes up without errors.
  {
    const page = await browser.newPage({ width: 1024, height: 768 });
    const r = await openPlayer(page, playerUrl(base, [['pack', 'packs/brain.limner'], ['mode', 'slice']]));
    const errors = r.console.filter((l) => l.startsWith('pageerror'));
    if (!r.ready) fail('with controls', r.title);
    else if (errors.length) fail('with controls', errors.join('; '));
    else pass('with controls', `'${r.title}'`);
    // The image is framed beside the panel, not under it: the canvas ends where the panel's column
    // begins, fills the rest of the width, and draws at its own size.
    if (r.ready) {
      await page.waitForTimeout(300);
      const box = await page.evaluate(() => {
        const c = document.getElementById('view').getBoundingClientRect();
        const g = document.querySelector('.lil-gui.lil-root').getBoundingClientRect();
        const canvas = document.getElementById('view');
        return { cl: c.left, cr: c.right, gl: g.left, gr: g.right, buffer: canvas.width, css: c.width, dpr: devicePixelRatio };
      });
      fs.mkdirSync(artifacts, { recursive: true });
      await page.screenshot({ path: path.join(artifacts, 'framed-beside-panel.png') });
      const ok = box.cl === 0 && box.cr <= box.gl + 1 && box.gr >= 1024 - 1 && box.cr >= box.gl - 1 &&
        Math.abs(box.buffer - Math.round(box.css * box.dpr)) <= 1;
      if (!ok) fail('framed beside the panel', JSON.stringify(box));
      else pass('framed beside the panel', `canvas 0..${box.cr} px, panel ${box.gl}..${box.gr} px, drawing buffer ${box.buffer} px wide`);
    }
    await page.close();
  }

  // 8. Other element types: the same views against native.
  for (const p of otherPacks) {
    for (const mode of ['slice', 'volume']) {
      const name = `${p} ${mode}`;
      const { page, image } = await openAt([['mode', mode]], S512, name, p);
      await page.close();
      if (image) judge(`${name} 512x512`, image, await native(['--mode', mode], S512, path.join(packs, p)), mode === 'slice' ? SLICE : VOLUME);
    }
  }

  if (otherPacks.includes('engine_values.limner')) {  // a hidden value-range object hands its values on
    const name = 'engine_values.limner volume hide=housing';
    const { page, image } = await openAt([['mode', 'volume'], ['hide', 'housing']], S512, name, 'engine_values.limner');
    await page.close();
    if (image) judge(`${name} 512x512`, image, await native(['--mode', 'volume', '--hide', 'housing'], S512, path.join(packs, 'engine_values.limner')), VOLUME);
  }

  if (widePacks.length) {  // the smaller level opens and draws as limner-play draws it
    const name = 'wide_level.limner (--max-dim 2048) slice';
    const { page, image } = await openAt([['mode', 'slice'], ['plane', 'z=0.5']], S512, name, 'wide_level.limner');
    await page.close();
    if (image) judge(`${name} 512x512`, image, await native(['--mode', 'slice', '--plane', 'z=0.5'], S512, path.join(packs, 'wide_level.limner')), SLICE);
  }

  // 9. A saved view: view=NAME against limner-play render --view NAME; an unknown name is an error.
  {
    const { page, image } = await openAt([['view', 'lesson']], S512, 'view=lesson', 'brain_views.limner');
    await page.close();
    if (image) {
      judge('view=lesson 512x512 vs native --view lesson', image, await native(['--view', 'lesson'], S512, viewed), VOLUME);
      const plain = webImages.get('volume default camera');
      const moved = plain ? compare(image, plain, TOL) : null;
      if (!moved || moved.mean < 5) fail('view=lesson differs from the default view', moved ? `mean |d| ${moved.mean.toFixed(2)}` : 'no default image');
    }
    const bad = await browser.newPage({ width: 256, height: 256 });
    const r = await openPlayer(bad, playerUrl(base, [['pack', 'packs/brain_views.limner'], ['view', 'nope'], ['size', '64x64'], ['ui', '0']]));
    if (!r.error || !/^brain_views\.limner: no view named 'nope'.*'lesson'/.test(r.error)) fail('view=nope', `title '${r.title}'`);
    else pass('view=nope', `'${r.title}'`);
    await bad.close();
  }

  // 10. Mouse and panel: a drag orbits, the wheel zooms, a slice drag pans, a checkbox hides an object.
  {
    const page = await browser.newPage({ width: 900, height: 600 });
    const r = await openPlayer(page, playerUrl(base, [['pack', 'packs/brain.limner'], ['mode', 'volume']]));
    if (!r.ready) fail('interaction', r.title);
    else {
      const changed = (a, b) => (a.width === b.width && a.height === b.height ? compare(a, b, TOL).mean : 255);
      const steps = [];
      const before = await grab(page);
      await page.mouse.move(300, 300);
      await page.mouse.down();
      await page.mouse.move(420, 280, { steps: 6 });
      await page.mouse.up();
      const orbited = await grab(page);
      steps.push(['drag orbits', changed(before, orbited)]);
      await page.mouse.move(300, 300);
      await page.mouse.wheel(0, -400);
      const zoomed = await grab(page);
      steps.push(['wheel zooms', changed(orbited, zoomed)]);
      const folder = page.locator('.lil-gui', { has: page.locator(':scope > .lil-title', { hasText: /^frontal$/ }) });
      await folder.locator(':scope > .lil-title').click();  // opens the object's folder
      await folder.getByRole('checkbox').first().click();
      const hidden = await grab(page);
      steps.push(['the visible checkbox hides frontal', changed(zoomed, hidden)]);
      await page.locator('.lil-gui select').first().selectOption('slice');
      const slice = await grab(page);
      await page.mouse.move(300, 300);
      await page.mouse.down();
      await page.mouse.move(360, 330, { steps: 4 });
      await page.mouse.up();
      const panned = await grab(page);
      steps.push(['mode slice', changed(hidden, slice)], ['slice drag pans', changed(slice, panned)]);
      const title = await page.title();
      const errors = r.console.filter((l) => l.startsWith('pageerror'));
      const what = steps.map(([k, v]) => `${k} (mean |d| ${v.toFixed(1)})`).join(', ');
      if (title !== 'limner: ready' || errors.length || steps.some(([, v]) => v < 1)) {
        fail('interaction', `${what}; title '${title}'${errors.length ? '; ' + errors.join('; ') : ''}`);
        saveArtifacts('interaction', { before, orbited, zoomed, hidden, slice, panned });
      } else {
        pass('interaction', what);
        if (process.env.LIMNER_KEEP_IMAGES) saveArtifacts('interaction', { before, orbited, zoomed, hidden, slice, panned });
      }
    }
    await page.close();
  }

  // 10b. Touch (a Chromebook's screen): one finger orbits, two fingers spread apart zoom in.
  {
    const page = await browser.newPage({ width: 600, height: 600 });
    const r = await openPlayer(page, playerUrl(base, [['pack', 'packs/brain.limner'], ['size', '512x512'], ['ui', '0']]));
    if (!r.ready) fail('touch', r.title);
    else {
      const cdp = await page.context().newCDPSession(page);
      await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 5 });
      const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], i) => ({ x, y, id: i + 1 })) });
      const lit = (img) => {  // pixels of the volume, not the black background
        let n = 0;
        for (let i = 0; i < 512 * 512; ++i) if (img.data[4 * i] + img.data[4 * i + 1] + img.data[4 * i + 2] > 30) ++n;
        return n;
      };
      const before = await grab(page);
      await touch('touchStart', [[250, 250]]);
      for (let k = 1; k <= 6; ++k) await touch('touchMove', [[250 + 15 * k, 250]]);
      await touch('touchEnd', []);
      const orbited = await grab(page);
      await touch('touchStart', [[230, 256], [280, 256]]);
      for (let k = 1; k <= 6; ++k) await touch('touchMove', [[230 - 10 * k, 256], [280 + 10 * k, 256]]);
      await touch('touchEnd', []);
      const pinched = await grab(page);
      const drag = compare(before, orbited, TOL).mean;
      const grow = lit(pinched) / Math.max(1, lit(orbited));
      const what = `one-finger drag changes the view (mean |d| ${drag.toFixed(1)}), a spreading pinch shows the volume ${grow.toFixed(2)}x as large`;
      if (drag >= 1 && grow >= 1.2 && (await page.title()) === 'limner: ready') pass('touch', what);
      else {
        fail('touch', what);
        saveArtifacts('touch', { before, orbited, pinched });
      }
    }
    await page.close();
  }

  // 10c. "link to this view": after a drag, a zoom, a hidden object and a clip plane, the link
  // (also put in the address bar) redraws the same pixels in a new tab.
  {
    const page = await browser.newPage({ width: 800, height: 600 });
    const r = await openPlayer(page, playerUrl(base, [['pack', 'packs/brain.limner'], ['size', '512x512']]));
    if (!r.ready) fail('link', r.title);
    else {
      await page.mouse.move(200, 250);
      await page.mouse.down();
      await page.mouse.move(120, 200, { steps: 5 });
      await page.mouse.up();
      await page.mouse.wheel(0, -200);
      const folder = page.locator('.lil-gui', { has: page.locator(':scope > .lil-title', { hasText: /^parietal$/ }) });
      await folder.locator(':scope > .lil-title').click();
      await folder.getByRole('checkbox').first().click();
      const cut = page.locator('.lil-gui', { has: page.locator(':scope > .lil-title', { hasText: /^cutaway/ }) });
      await cut.locator(':scope > .lil-title').click();
      await cut.locator('select').selectOption('y');
      await settle(page);
      await page.getByText('link to this view', { exact: true }).click();
      await settle(page);
      const link = await page.evaluate(() => window.limner.link());
      const shown = page.url() === link;
      const a = { width: 512, height: 512, data: await webPixels(page) };
      const other = await browser.newPage({ width: 600, height: 600 });
      const r2 = await openPlayer(other, link);
      if (!r2.ready) fail('link', `${r2.title} (${link})`);
      else {
        const b = { width: 512, height: 512, data: await webPixels(other) };
        const c = compare(a, b, 0);
        const what = `mean |d| ${c.mean.toFixed(3)}, max ${c.max}; in the address bar: ${shown}; ${link.length} characters: ${decodeURIComponent(link.slice(link.indexOf('?')))}`;
        if (c.max <= 1 && shown && /hide=parietal/.test(link) && /cut=plane/.test(decodeURIComponent(link))) pass('link to this view', what);
        else {
          fail('link to this view', what);
          saveArtifacts('link', { original: a, reopened: b, diff: diffImage(a, b) });
        }
      }
      await other.close();
    }
    await page.close();
  }

  // 11. A pack from the file picker replaces the first, with its own defaults (the URL's options
  // name the first pack's objects and do not carry over).
  if (otherPacks.length) {
    const file = 'ct_i16.limner';  // the CT: a volume with much to see
    const page = await browser.newPage({ width: 640, height: 480 });
    const r = await openPlayer(page, playerUrl(base, [['pack', 'packs/brain.limner'], ['mode', 'slice'], ['hide', 'frontal']]));
    if (!r.ready) fail('file picker', r.title);
    else {
      await page.setInputFiles('#picker', path.join(packs, file));
      const ok = await page
        .waitForFunction((f) => document.title === 'limner: ready' && (document.querySelector('.lil-title')?.textContent ?? '').includes(f), file, { timeout: 60000 })
        .then(() => true, () => false);
      if (!ok) fail('file picker', `title '${await page.title()}' after choosing ${file}`);
      else {
        // The canvas is framed beside the panel: compare at the size it draws.
        const [w, h] = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
        const image = { width: w, height: h, data: await webPixels(page) };
        judge(`file picker: ${file} ${w}x${h} vs native defaults`, image, await native([], [w, h], path.join(packs, file)), VOLUME);
      }
    }
    await page.close();
  }

  // 7. The server: MIME types and lengths the player relies on; nothing outside dist/ and packs/.
  {
    const problems = [];
    const assets = fs.existsSync(path.join(dist, 'assets')) ? fs.readdirSync(path.join(dist, 'assets')) : [];
    const want = { '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css' };
    for (const a of ['index.html', ...assets.map((x) => `assets/${x}`)]) {
      const res = await fetch(base + a, { method: 'HEAD' });
      const type = res.headers.get('content-type') ?? '';
      const expect = a.endsWith('.html') ? 'text/html' : want[path.extname(a)];
      if (res.status !== 200) problems.push(`${a}: ${res.status}`);
      else if (expect && !type.startsWith(expect)) problems.push(`${a}: ${type}`);
      if (Number(res.headers.get('content-length')) !== fs.statSync(path.join(dist, a)).size) problems.push(`${a}: Content-Length`);
    }
    const head = await fetch(base + 'packs/brain.limner', { method: 'HEAD' });
    if (Number(head.headers.get('content-length')) !== size) problems.push(`brain.limner Content-Length ${head.headers.get('content-length')}`);
    for (const bad of ['packs/..%2Fpacks%2Fbrain.limner', '..%2Fpackage.json', 'assets/..%2F..%2Fpackage.json', 'packs/']) {
      const res = await fetch(base + bad);
      if (res.status !== 404) problems.push(`${bad}: ${res.status}, not 404`);
    }
    if (problems.length) fail('server', problems.join('; '));
    else pass('server', `${assets.length + 1} dist files with their types and lengths, pack Content-Length ${size}, traversal refused`);
  }

  if (browser.foreign.length) fail('no foreign requests', browser.foreign.slice(0, 5).join(' '));
  else pass('no foreign requests', 'the pages asked nothing of any other origin');
} catch (e) {
  fail('harness', e.stack || String(e));
} finally {
  await browser.close();
  await server.close();
  fs.rmSync(tmp, { recursive: true, force: true });
}

say(`${failures.length ? `${failures.length} FAILED` : 'all passed'} in ${((Date.now() - started) / 1000).toFixed(1)} s`);
for (const f of failures) console.log(`  - ${f.split('\n')[0]}`);
process.exit(failures.length ? 1 : 0);
