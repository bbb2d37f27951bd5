// Getting a pack's bytes: a URL (with download progress) or a File (picker, drag-and-drop),
// then the reader and the scene. Failures become one-line messages naming the pack.
import { Pack, PackError } from './pack';
import { loadScene, type Scene } from './scene';

export type Progress = (stage: string, fraction: number | null) => void;

export async function fetchPack(url: string, progress: Progress): Promise<{ bytes: Uint8Array; name: string }> {
  const name = decodeURIComponent(url.split(/[?#]/)[0].split('/').pop() || url);
  let response: Response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`${name}: could not fetch ${url} (${e instanceof Error ? e.message : e})`);
  }
  if (!response.ok) throw new Error(`${name}: ${url} answered HTTP ${response.status} ${response.statusText}`.trim());
  const total = Number(response.headers.get('Content-Length')) || 0;
  if (!response.body) return { bytes: new Uint8Array(await response.arrayBuffer()), name };
  // Read into one buffer of the announced size (growing it if the server was wrong).
  let buffer = new Uint8Array(total > 0 ? total : 1 << 20);
  let length = 0;
  const reader = response.body.getReader();
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    if (length + value.length > buffer.length) {
      const grown = new Uint8Array(Math.max(buffer.length * 2, length + value.length));
      grown.set(buffer.subarray(0, length));
      buffer = grown;
    }
    buffer.set(value, length);
    length += value.length;
    progress('downloading', total > 0 ? length / total : null);
  }
  return { bytes: buffer.subarray(0, length), name };
}

export async function readFile(file: File, progress: Progress): Promise<{ bytes: Uint8Array; name: string }> {
  progress('reading', null);
  return { bytes: new Uint8Array(await file.arrayBuffer()), name: file.name };
}

export function describeError(e: unknown): string {
  if (e instanceof PackError) return `${e.code}: ${e.message}`;
  if (e instanceof RangeError) return `out_of_memory: ${e.message}`;  // a typed array too large to allocate
  return e instanceof Error ? e.message : String(e);
}

export async function openScene(bytes: Uint8Array, name: string, progress: Progress, phases?: Record<string, number>): Promise<Scene> {
  progress('checking', null);
  await new Promise((r) => setTimeout(r, 0));  // let the page paint the stage first
  try {
    const pack = await Pack.open(bytes, name);
    progress('decoding', null);
    await new Promise((r) => setTimeout(r, 0));
    return loadScene(pack, phases);
  } catch (e) {
    throw new Error(`${name}: ${describeError(e)}`);
  }
}
