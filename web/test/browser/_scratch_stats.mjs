import { startServer } from '../../serve.mjs';
import { launchChromium, openPlayer, chromiumArgs } from './chromium.mjs';
if (process.env.GL === 'llvmpipe') { const i = chromiumArgs.indexOf('--use-angle=swiftshader'); chromiumArgs[i] = '--use-angle=gl-egl'; }
const server = await startServer({ packs: ['/work/main/out/brain.limner'] });
const b = await launchChromium({ origin: server.url.replace(/\/$/, '') });
for (const q of ['mode=slice', 'mode=volume']) {
  const page = await b.newPage({ width: 512, height: 512 });
  const r = await openPlayer(page, `${server.url}?pack=packs/brain.limner&size=512x512&ui=0&${q}`);
  const s = await page.evaluate(() => window.limner.stats());
  const t = await page.evaluate(() => window.limner.renderTimed(8, { turn: true }));
  console.log(q, r.title, JSON.stringify({ ...s, phases: Object.fromEntries(Object.entries(s.phases).map(([k, v]) => [k, Math.round(v)])) }), t.map((x) => x.toFixed(0)).join(' '));
  await page.close();
}
await b.close(); await server.close(); process.exit(0);
