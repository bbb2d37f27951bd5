import { startServer } from '../../serve.mjs';
import { launchChromium, openPlayer } from './chromium.mjs';
const server = await startServer({ packs: ['/work/main/out/brain.limner'] });
const origin = server.url ?? `http://127.0.0.1:${server.address().port}/`;
console.log('origin', origin);
const b = await launchChromium({ origin: origin.replace(/\/$/, '') });
for (const [name, q, vp] of [
  ['ui_slice', 'pack=packs/brain.limner&mode=slice', { width: 1280, height: 800 }],
  ['ui_volume', 'pack=packs/brain.limner', { width: 1280, height: 800 }],
  ['zoom_slice', 'pack=packs/brain.limner&mode=slice&size=800x800&ui=0&slice-view=20,10,6', { width: 800, height: 800 }],
  ['cut_volume', 'pack=packs/brain.limner&size=800x800&ui=0&cut=x>0.5&camera=30,20,0.7', { width: 800, height: 800 }],
]) {
  const page = await b.newPage(vp);
  const r = await openPlayer(page, `${origin}?${q}`);
  console.log(name, r.title, r.console.join(' | '));
  await page.screenshot({ path: `/tmp/shots/${name}.png` });
  await page.close();
}
await b.close();
server.close?.();
process.exit(0);
