// The page: loads a pack (?pack=URL, file picker, drag-and-drop), draws it with the WebGL2
// renderer, applies the URL's render options, and reports `limner: ready` or
// `limner: error: <message>` in the title after the first complete frame.
import type GUI from 'lil-gui';
import { buildPanel } from './gui';
import { attachInteraction, orbit } from './interaction';
import { fetchPack, openScene, readFile, type Progress } from './load';
import { applyQuery, readPageParams, viewQuery, type PageParams } from './params';
import { prebuildProgram } from './render/program';
import { Renderer } from './render/renderer';
import { extent } from './scene';

const canvas = document.getElementById('view') as HTMLCanvasElement;
const status = document.getElementById('status') as HTMLDivElement;
const bar = document.getElementById('progress') as HTMLProgressElement;
const picker = document.getElementById('picker') as HTMLInputElement;
const overlay = document.getElementById('overlay') as HTMLDivElement;
const choose = document.getElementById('choose') as HTMLButtonElement;

let page: PageParams;
let renderer: Renderer | null = null;
let packFromUrl = false;  // the pack shown came from ?pack= (a link can name it)
let gui: GUI | null = null;
let quality = 1;
let interacting = false;
let lastFullMs = 0;
let scheduled = false;
let firstFrameMs = 0, loadMs = 0, wholeMs = 0;  // wholeMs: when the last byte of the pack was in and checked
const phases: Record<string, number> = {};  // ms per loading phase, for bench/web
function phase(name: string, since: number): number { const now = performance.now(); phases[name] = now - since; return now; }
const gl = canvas.getContext('webgl2', { antialias: false, depth: false, stencil: false, alpha: true, premultipliedAlpha: false, preserveDrawingBuffer: true });

function showStatus(text: string, fraction: number | null = null, error = false): void {
  status.textContent = text;
  status.hidden = text === '';
  status.classList.toggle('error', error);
  bar.hidden = fraction === null;
  if (fraction !== null) bar.value = fraction;
  overlay.hidden = status.hidden && bar.hidden && choose.hidden;  // ui=0 leaves only the canvas
}

function fail(message: string): void {
  document.title = `limner: error: ${message}`;
  showStatus(message, null, true);
  canvas.hidden = renderer === null;
}

const progress: Progress = (stage, fraction) =>
  showStatus(`${stage}${fraction !== null ? ` ${Math.round(fraction * 100)}%` : '…'}`, fraction);

// Canvas size: `size` CSS pixels at device pixel ratio 1, or the window at the device ratio.
function drawingSize(scale: number): [number, number] {
  if (page.size) return [Math.max(1, Math.round(page.size[0] * scale)), Math.max(1, Math.round(page.size[1] * scale))];
  const dpr = Math.min(window.devicePixelRatio || 1, 2) * quality * scale;
  return [Math.max(1, Math.round(canvas.clientWidth * dpr)), Math.max(1, Math.round(canvas.clientHeight * dpr))];
}

function draw(scale = 1): number {
  if (!renderer || !gl) return 0;
  const [w, h] = drawingSize(scale);
  if (canvas.width !== w || canvas.height !== h) [canvas.width, canvas.height] = [w, h];
  const t0 = performance.now();
  renderer.render(w, h);
  const px = new Uint8Array(4);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);  // waits for the frame: honest timings
  return performance.now() - t0;
}

// While the camera moves, frames at a resolution that keeps them near 40 ms; a full one after.
function requestDraw(): void {
  if (scheduled) return;
  scheduled = true;
  requestAnimationFrame(() => {
    scheduled = false;
    if (interacting && lastFullMs > 50) draw(Math.min(1, Math.max(0.25, Math.sqrt(40 / lastFullMs))));
    else lastFullMs = draw();
    const err = gl!.getError();
    if (err !== gl!.NO_ERROR) fail(`WebGL error 0x${err.toString(16)} while drawing`);
  });
}

function currentLink(): string {
  const q = viewQuery(renderer!);
  for (const key of ['ui', 'size']) {
    const v = page.query.get(key);
    if (v !== null) q.set(key, v);
  }
  const url = new URL(location.href);
  url.search = '';
  const pack = page.query.get('pack');
  return `${url.href}?${pack !== null && packFromUrl ? `pack=${encodeURIComponent(pack)}&` : ''}${q.toString()}`;
}

// "link to this view": into the address bar, and the clipboard where the browser allows it
// (secure pages only), else shown to copy by hand.
async function shareLink(): Promise<void> {
  const link = currentLink();
  history.replaceState(null, '', link);
  try {
    await navigator.clipboard.writeText(link);
    showStatus('link to this view copied');
  } catch {
    showStatus(`link to this view:\n${link}`);
  }
}

// A panel slider being dragged draws like a moving camera: previews, then one full frame once
// it has rested for 200 ms.
let restTimer = 0;
function changedBriefly(): void {
  interacting = true;
  window.clearTimeout(restTimer);
  restTimer = window.setTimeout(() => {
    interacting = false;
    requestDraw();
  }, 200);
  requestDraw();
}

// The URL's render options apply to the pack the URL names; a dropped or chosen pack opens with
// its own defaults (its objects may have other names).
let loads = 0;  // start() calls so far: a pack's late download result is for that pack only
async function start(source: { url?: string; file?: File }): Promise<void> {
  const t0 = performance.now();
  const generation = ++loads;
  document.body.classList.remove('empty');
  choose.hidden = true;
  renderer?.dispose();
  renderer = null;
  packFromUrl = source.url !== undefined;
  gui?.destroy();
  gui = null;
  document.title = 'limner';
  try {
    if (!gl) throw new Error('this browser has no WebGL2 (needed to draw packs)');
    const arriving = source.url ? await fetchPack(source.url, progress) : await readFile(source.file!, progress);
    const name = arriving.name;
    let t = phase('fetch', t0);
    const scene = await openScene(arriving, progress, phases);
    t = phase('open+decode', t);
    showStatus('uploading…');
    await new Promise((r) => setTimeout(r, 0));
    t = performance.now();
    renderer = new Renderer(gl, scene);
    try {
      if (source.url) applyQuery(renderer, page.query, (m) => console.warn(`limner: ${m}`));
    } catch (e) {
      throw new Error(`${name}: ${e instanceof Error ? e.message : String(e)}`);  // a bad parameter, named with the pack
    }
    t = phase('upload', t);
    loadMs = performance.now() - t0;
    canvas.hidden = false;
    lastFullMs = draw();
    phase('first draw', t);
    const err = gl.getError();
    if (err !== gl.NO_ERROR) throw new Error(`WebGL error 0x${err.toString(16)} during the first frame`);
    firstFrameMs = performance.now();
    const settled = () => showStatus(scene.viewsError ? `views not shown: ${scene.viewsError}` : '');
    settled();
    // The first picture may come before the end of the file (MASK, META): the rest is checked as it lands.
    arriving.rest.then(() => {
      if (generation !== loads) return;  // another pack was opened since
      wholeMs = performance.now();
      settled();
    }, (e: unknown) => {
      if (generation === loads) fail(e instanceof Error ? e.message : String(e));
    });
    if (page.ui) {
      gui = buildPanel(renderer, { changed: changedBriefly, openFile: () => picker.click(), shareLink: () => void shareLink(), setQuality: (q) => { quality = q; requestDraw(); } },
        (m) => showStatus(m));
      // The image is framed beside the panel's column, not under it (style.css, body.framed).
      document.body.style.setProperty('--panel-width', `${gui.domElement.offsetWidth}px`);
      document.body.classList.add('framed');
      requestDraw();
    }
    document.title = 'limner: ready';
  } catch (e) {
    fail(e instanceof Error ? e.message : String(e));
  }
}

// Test and bench hook (web/test/browser, bench/web): exact pixels and honest frame times.
const hook = {
  async pixels(): Promise<Uint8Array> {
    if (!gl || !renderer) throw new Error('no frame yet');
    const [w, h] = [canvas.width, canvas.height];
    const raw = new Uint8Array(w * h * 4), out = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, raw);
    for (let y = 0; y < h; ++y) out.set(raw.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    return out;
  },
  async pixelsBase64(): Promise<string> {
    const px = await hook.pixels();
    let s = '';
    for (let i = 0; i < px.length; i += 0x8000) s += String.fromCharCode(...px.subarray(i, i + 0x8000));
    return btoa(s);
  },
  async renderTimed(frames: number, opts: { turn?: boolean; mode?: 'slice' | 'volume'; size?: [number, number] } = {}): Promise<number[]> {
    if (!renderer) throw new Error('no pack loaded');
    if (opts.mode) renderer.view.mode = opts.mode;
    if (opts.size) {
      page.size = opts.size;
      canvas.style.width = `${opts.size[0]}px`;
      canvas.style.height = `${opts.size[1]}px`;
    }
    const times: number[] = [];
    const plane = renderer.view.plane;
    const span = 0.6 * Math.max(...extent(renderer.scene));
    for (let i = 0; i < frames; ++i) {
      if (opts.turn !== false) {
        if (renderer.view.mode === 'volume') orbit(renderer, 360 / frames, 0);
        else {  // the plane sweeps along its normal through the middle 60% of the volume
          const t = (i / frames - 0.5) * span;
          renderer.view.plane = { point: [0, 1, 2].map((k) => plane.point[k] + plane.normal[k] * t) as typeof plane.point, normal: plane.normal };
        }
      }
      times.push(draw());
    }
    renderer.view.plane = plane;
    return times;
  },
  // A link to the current view: this page's pack, size and ui, and the view's parameters.
  link(): string {
    if (!renderer) throw new Error('no pack loaded');
    return currentLink();
  },
  stats(): { firstFrameMs: number; wholeMs: number; loadMs: number; textureBytes: number; jsHeapBytes: number | null; phases: Record<string, number> } {
    const memory = (performance as unknown as { memory?: { usedJSHeapSize: number } }).memory;
    return { firstFrameMs, wholeMs, loadMs, textureBytes: renderer?.textureBytes ?? 0, jsHeapBytes: memory ? memory.usedJSHeapSize : null, phases: { ...phases } };
  },
};
(window as unknown as { limner: typeof hook }).limner = hook;

function main(): void {
  try {
    page = readPageParams(location.search);
  } catch (e) {
    page = { pack: null, size: null, ui: true, query: new URLSearchParams() };
    fail(e instanceof Error ? e.message : String(e));
    return;
  }
  document.body.classList.toggle('bare', !page.ui);
  if (page.size) {
    canvas.style.width = `${page.size[0]}px`;
    canvas.style.height = `${page.size[1]}px`;
    document.body.classList.add('fixed');
  }
  attachInteraction(canvas, () => renderer, (on) => { interacting = on; requestDraw(); });
  window.addEventListener('resize', requestDraw);
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    fail('the WebGL context was lost (the GPU was reset or ran out of memory); reload the page');
  });
  picker.addEventListener('change', () => { if (picker.files?.[0]) void start({ file: picker.files[0] }); });
  document.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dropping'); });
  document.addEventListener('dragleave', () => document.body.classList.remove('dropping'));
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    document.body.classList.remove('dropping');
    const file = e.dataTransfer?.files[0];
    if (file) void start({ file });
  });
  if (page.pack) {
    // The shader compiles (in the browser's GPU process) while the pack downloads.
    if (gl) prebuildProgram(gl, page.query.get('mode') === 'slice' ? 'slice.frag' : 'volume.frag', () => renderer !== null);
    void start({ url: page.pack });
  }
  choose.hidden = page.pack !== null || !page.ui;
  document.body.classList.toggle('empty', !page.pack && page.ui);
  if (!page.pack) showStatus(page.ui ? 'Limner: illustrated CT and MRI volumes.\nDrop a .limner pack here, or choose one.' : 'no pack: add ?pack=URL');
}

main();
