// Debian's Chromium, headless, WebGL2 on SwiftShader (no GPU needed), for the browser tests and
// bench/web. A fresh profile each launch; every request that is not to our own server is aborted
// and recorded (the page must load nothing from elsewhere, and the browser downloads nothing).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const chromiumPath = process.env.LIMNER_CHROMIUM || '/usr/bin/chromium';

// WebGL2 on the CPU: SwiftShader (Chromium's own, what a machine without a GPU gets) or Mesa's
// llvmpipe through ANGLE's GL-on-EGL back end (the rasteriser limner-play runs on here).
export const webglArgs = {
  swiftshader: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  llvmpipe: ['--use-angle=gl-egl'],
};

export const chromiumArgs = [
  '--no-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
  '--force-color-profile=srgb',
  '--ignore-gpu-blocklist',
];

// Resolves to { context, newPage(viewport), foreign: [urls aborted], close() }.
export async function launchChromium({ origin, webgl = process.env.LIMNER_WEBGL || 'swiftshader' }) {
  if (!webglArgs[webgl]) throw new Error(`unknown WebGL back end '${webgl}' (swiftshader or llvmpipe)`);
  if (!fs.existsSync(chromiumPath)) {
    throw new Error(`no Chromium at ${chromiumPath} (Debian package chromium: scripts/setup installs it)`);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'limner-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: [...chromiumArgs, ...webglArgs[webgl]],
    viewport: { width: 1024, height: 768 },
    deviceScaleFactor: 1,
    acceptDownloads: false,
    serviceWorkers: 'block',
  });
  const foreign = [];
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith(origin) || url.startsWith('data:') || url.startsWith('blob:')) return route.continue();
    foreign.push(url);
    return route.abort();
  });
  for (const p of context.pages()) await p.close();
  return {
    context,
    foreign,
    async newPage(viewport = { width: 1024, height: 768 }) {
      const page = await context.newPage();
      await page.setViewportSize(viewport);
      return page;
    },
    async close() {
      await context.close().catch(() => {});
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Opens `url` and waits for the player's title: 'limner: ready' or 'limner: error: ...'.
// Resolves to { title, ready, error, console: [lines] }.
export async function openPlayer(page, url, { timeout = 90000 } = {}) {
  const lines = [];
  page.on('console', (m) => lines.push(`console.${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => lines.push(`pageerror: ${e.message}`));
  await page.goto(url, { waitUntil: 'domcontentloaded', timeout });
  try {
    await page.waitForFunction(() => document.title === 'limner: ready' || document.title.startsWith('limner: error'), null, {
      timeout,
      polling: 50,
    });
  } catch {
    const title = await page.title().catch(() => '?');
    return { title, ready: false, error: `timed out after ${timeout} ms (title '${title}')`, console: lines };
  }
  const title = await page.title();
  const ready = title === 'limner: ready';
  return { title, ready, error: ready ? null : title.replace(/^limner: error:\s*/, ''), console: lines };
}

// The current frame as RGBA bytes, top row first, through window.limner.pixels() (base64 across
// the protocol: a Uint8Array or number[] of a megapixel would be slow as JSON).
export async function webPixels(page) {
  const b64 = await page.evaluate(async () => {
    const p = await window.limner.pixels();
    const bytes = p instanceof Uint8Array ? p : Uint8Array.from(p);
    let s = '';
    for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    return btoa(s);
  });
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

// Builds a player URL: base + '?' + params, where params is [[key, value]...] (repeatable keys).
export function playerUrl(base, params) {
  const q = new URLSearchParams();
  for (const [k, v] of params) q.append(k, String(v));
  return `${base}?${q.toString()}`;
}
