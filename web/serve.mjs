// A zero-dependency static server for the web player: web/dist at / and packs at /packs/.
// Used by scripts/serve, the browser tests (test/browser/run.mjs) and bench/web/run.mjs.
//
//   node web/serve.mjs [--host 127.0.0.1] [--port 8765] [--dist DIR] [--rate MB_PER_S] [PACK_OR_DIR...]
//
// Each PACK is served as /packs/<its file name>; a directory serves every file in it the same way.
// Responses carry Content-Length (the player shows download progress from it), are never
// compressed (the length is the file's) and are not cached (a rebuilt dist or a rebaked pack is
// what the next load gets). GET and HEAD only; single byte ranges are honoured.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const defaultDist = path.join(here, 'dist');

const types = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.glsl': 'text/plain; charset=utf-8',
  '.woff2': 'font/woff2',
  '.limner': 'application/octet-stream',
};
export const mimeType = (file) => types[path.extname(file).toLowerCase()] ?? 'application/octet-stream';

// name -> absolute file path, from files and directories (a directory is read at each request,
// so files written into it later are served too).
function packResolver(packs) {
  const files = new Map();
  const dirs = [];
  for (const p of packs) {
    const abs = path.resolve(p);
    let st;
    try {
      st = fs.statSync(abs);
    } catch {
      throw new Error(`serve: no such pack or directory: ${p}`);
    }
    if (st.isDirectory()) dirs.push(abs);
    else files.set(path.basename(abs), abs);
  }
  return (name) => {
    if (files.has(name)) return files.get(name);
    for (const d of dirs) {
      const f = path.join(d, name);
      if (fs.existsSync(f)) return f;
    }
    return null;
  };
}

function send(res, status, text) {
  const body = Buffer.from(text + '\n');
  res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', 'Content-Length': body.length, 'Cache-Control': 'no-store' });
  res.end(body);
}

// Returns an http.Server (not yet listening). options: { dist, packs: [file or dir...], log(line),
// rate (pack bytes per second, 0 = unlimited: a school network, for bench/web), hold (pack name ->
// { at, release }: see sendPaced; for the browser tests) }.
export function createServer({ dist = defaultDist, packs = [], log = null, rate = 0, hold = {} } = {}) {
  const root = path.resolve(dist);
  const findPack = packResolver(packs);
  return http.createServer((req, res) => {
    const done = (status) => log && log(`${status} ${req.method} ${req.url}`);
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.setHeader('Allow', 'GET, HEAD');
      done(405);
      return send(res, 405, 'method not allowed');
    }
    let pathname;
    try {
      pathname = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    } catch {
      done(400);
      return send(res, 400, 'bad request');
    }
    let file = null;
    if (pathname.startsWith('/packs/')) {
      const name = pathname.slice('/packs/'.length);
      if (name && !name.includes('/') && !name.includes('\\') && name !== '..' && name !== '.') file = findPack(name);
    } else {
      const rel = pathname.endsWith('/') ? pathname + 'index.html' : pathname;
      const abs = path.join(root, path.normalize(rel));
      if (abs === root || abs.startsWith(root + path.sep)) file = abs;
    }
    let st = null;
    try {
      if (file) st = fs.statSync(file);
    } catch {
      st = null;
    }
    if (!st || !st.isFile()) {
      done(404);
      return send(res, 404, `not found: ${pathname}`);
    }
    const headers = {
      'Content-Type': mimeType(file),
      'Cache-Control': 'no-store',
      'Accept-Ranges': 'bytes',
      'X-Content-Type-Options': 'nosniff',
    };
    let start = 0;
    let end = st.size - 1;
    let status = 200;
    const range = /^bytes=(\d*)-(\d*)$/.exec(req.headers.range ?? '');
    if (range && (range[1] || range[2])) {
      if (range[1]) {
        start = Number(range[1]);
        if (range[2]) end = Math.min(Number(range[2]), st.size - 1);
      } else {
        start = Math.max(0, st.size - Number(range[2]));
      }
      if (start > end || start >= st.size) {
        res.writeHead(416, { 'Content-Range': `bytes */${st.size}`, 'Content-Length': 0 });
        done(416);
        return res.end();
      }
      status = 206;
      headers['Content-Range'] = `bytes ${start}-${end}/${st.size}`;
    }
    headers['Content-Length'] = st.size === 0 ? 0 : end - start + 1;
    res.writeHead(status, headers);
    done(status);
    if (req.method === 'HEAD' || st.size === 0) return res.end();
    const held = hold[path.basename(file)];
    if (pathname.startsWith('/packs/') && (rate > 0 || held)) return void sendPaced(res, file, start, end, rate, held);
    const stream = fs.createReadStream(file, { start, end, highWaterMark: 1 << 20 });  // 1 MiB reads: 64 KiB ones made a 43 MB pack take ~1 s on loopback
    stream.on('error', () => res.destroy());
    res.on('close', () => stream.destroy());
    stream.pipe(res);
  });
}

// A pack's bytes [start, end] at `rate` bytes per second (0: as fast as they go), and with
// `held` = { at, release }: the first `at` bytes, then a wait for `release`, a promise of 'rest'
// (send the others) or 'close' (drop the connection, as a network that fails would).
async function sendPaced(res, file, start, end, rate, held) {
  const chunk = 64 << 10;
  const buf = Buffer.alloc(chunk);
  const t0 = Date.now();
  let fh = null;
  try {
    fh = await fs.promises.open(file, 'r');
    for (let pos = start, sent = 0; pos <= end && !res.destroyed; ) {
      if (held && sent === held.at) {
        if ((await held.release) === 'close') return void res.destroy();
      }
      const limit = held && sent < held.at ? held.at - sent : chunk;
      const { bytesRead } = await fh.read(buf, 0, Math.min(chunk, limit, end - pos + 1), pos);
      if (bytesRead === 0) break;
      if (!res.write(Buffer.from(buf.subarray(0, bytesRead)))) await new Promise((r) => res.once('drain', r));
      pos += bytesRead;
      sent += bytesRead;
      const due = rate > 0 ? t0 + (sent / rate) * 1000 : 0;
      if (due > Date.now()) await new Promise((r) => setTimeout(r, due - Date.now()));
    }
    res.end();
  } catch {
    res.destroy();
  } finally {
    await fh?.close();
  }
}

// Starts a server; resolves to { server, url, port, close() }. port 0 picks a free one.
export function startServer({ host = '127.0.0.1', port = 0, ...options } = {}) {
  const server = createServer(options);
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => {
      server.off('error', reject);
      const actual = server.address().port;
      resolve({
        server,
        port: actual,
        url: `http://${host}:${actual}/`,
        close: () =>
          new Promise((r) => {
            server.closeAllConnections?.();
            server.close(() => r());
          }),
      });
    });
  });
}

async function main(argv) {
  let host = '127.0.0.1';
  let port = 8765;
  let dist = defaultDist;
  let quiet = false;
  let rate = 0;
  const packs = [];
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--host') host = argv[++i];
    else if (a === '--port') port = Number(argv[++i]);
    else if (a === '--dist') dist = argv[++i];
    else if (a === '--quiet') quiet = true;
    else if (a === '--rate') rate = Number(argv[++i]) * 1e6;
    else if (a === '-h' || a === '--help') {
      console.log('usage: node web/serve.mjs [--host 127.0.0.1] [--port 8765] [--dist DIR] [--quiet] [--rate MB_PER_S] [PACK_OR_DIR...]');
      return;
    } else packs.push(a);
  }
  if (!fs.existsSync(path.join(dist, 'index.html'))) {
    console.error(`serve: ${path.join(dist, 'index.html')} is missing: build it with (cd web && npm ci && npm run build)`);
    process.exit(1);
  }
  let s;
  try {
    s = await startServer({ host, port, dist, packs, rate, log: quiet ? null : (line) => console.log(line) });
  } catch (e) {
    console.error(`serve: ${e.code === 'EADDRINUSE' ? `${host}:${port} is in use (--port N picks another)` : e.message}`);
    process.exit(1);
  }
  console.log(`serving ${dist} on ${s.url} (Ctrl-C stops)`);
  const names = packs.flatMap((p) => (fs.statSync(p).isDirectory() ? fs.readdirSync(p) : [path.basename(p)]));
  if (names.length === 0) console.log(`open ${s.url} (no packs given: scripts/serve PACK.limner serves one under /packs/)`);
  for (const n of names) console.log(`open ${s.url}?pack=packs/${encodeURIComponent(n)}`);
  process.on('SIGINT', () => s.close().then(() => process.exit(0)));
  process.on('SIGTERM', () => s.close().then(() => process.exit(0)));
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main(process.argv.slice(2)).catch((e) => {
    console.error(`serve: ${e.message}`);
    process.exit(1);
  });
}
