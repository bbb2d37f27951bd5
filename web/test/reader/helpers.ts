// Paths and the C++ reference tool for the reader tests.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '../../..');
export const GOLDEN_DIR = join(REPO, 'tests/golden');

export function limnerPlay(): string {
  const p = process.env.LIMNER_PLAY ?? join(REPO, 'build/release/runtime/limner-play');
  if (!existsSync(p))
    throw new Error(`the C++ reference tool is missing: ${p} (build it with cmake --build build/release, or set LIMNER_PLAY)`);
  return p;
}

export function brainPackPath(): string {
  const p = process.env.LIMNER_BRAIN_PACK ?? join(REPO, 'out/brain.limner');
  if (!existsSync(p)) throw new Error(`the brain sample pack is missing: ${p} (bake it, or set LIMNER_BRAIN_PACK)`);
  return p;
}

export function readBytes(path: string): Uint8Array {
  const b = readFileSync(path);
  return new Uint8Array(b.buffer, b.byteOffset, b.byteLength);
}

/** `limner-play info PATH --json`, parsed (also for a pack it refuses: {valid: false, error, message}). */
export function cppInfo(path: string): Record<string, unknown> {
  const r = spawnSync(limnerPlay(), ['info', path, '--json'], { encoding: 'utf8', maxBuffer: 64 << 20 });
  if (r.error) throw r.error;
  return JSON.parse(r.stdout) as Record<string, unknown>;
}

/** info --json for many files: one process per file, two at a time, each writing FILE.json. */
export function cppInfoMany(files: string[]): Record<string, unknown>[] {
  const r = spawnSync('xargs', ['-0', '-P', '2', '-n', '16', 'sh', '-c', 'for f; do "$LP" info "$f" --json > "$f.json"; done', 'sh'], {
    input: files.join('\0'), encoding: 'utf8', env: { ...process.env, LP: limnerPlay() },
  });
  if (r.error) throw r.error;
  return files.map((f) => JSON.parse(readFileSync(f + '.json', 'utf8')) as Record<string, unknown>);
}

export function tempDir(): string {
  return mkdtempSync(join(tmpdir(), 'limner-reader-'));
}

export function writeTemp(dir: string, name: string, bytes: Uint8Array): string {
  const p = join(dir, name);
  writeFileSync(p, bytes);
  return p;
}

/** The C++ message without the "PATH: " prefix PackReader::open adds. */
export function stripPath(message: string, path: string): string {
  return message.startsWith(path + ': ') ? message.slice(path.length + 2) : message;
}
