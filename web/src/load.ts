// Getting a pack: a URL (streamed, with download progress) or a File (picker, drag-and-drop),
// then the reader and the scene. Failures become one-line messages naming the pack.
import { Pack, PackError } from './pack';
import { FileHeader as H } from './pack/contract';
import { loadScene, SCENE_KINDS, verifyUndrawn, type Scene } from './scene';

export type Progress = (stage: string, fraction: number | null) => void;

/**
 * A pack whose table and drawn sections (SCENE_KINDS) are in `pack.bytes`. The rest of the file
 * may still be arriving: `rest` settles when it has, and rejects with the pack's error when the
 * download ends short or long, or an undrawn section's checksum fails.
 */
export interface ArrivingPack {
  pack: Pack;
  name: string;
  rest: Promise<void>;
}

const kHeaderBytes = 128;
const kMaxPreallocated = 2 ** 32;  // a header's file_size above this is not trusted without Content-Length

/** Bytes [0, n) of the file must have arrived before the table and the drawn sections can be read. */
function drawablePrefix(pack: Pack): number {
  let end = pack.tableOffset + pack.sectionCount * pack.entrySize;
  for (const e of pack.entries) if (SCENE_KINDS.has(e.kind)) end = Math.max(end, e.offset + e.storedSize);
  return end;
}

function tableEnd(head: Uint8Array): number {
  const dv = new DataView(head.buffer, head.byteOffset, kHeaderBytes);
  return Number(dv.getBigUint64(H.table_offset, true)) + dv.getUint32(H.section_count, true) * dv.getUint32(H.entry_size, true);
}

/**
 * Streams `url`. Resolves as soon as the sections the player draws have arrived (a pack written
 * table first has them before MASK and META), so that the first picture need not wait for the
 * whole file. A pack written table last is drawable only once all of it is in.
 */
export async function fetchPack(url: string, progress: Progress): Promise<ArrivingPack> {
  const name = decodeURIComponent(url.split(/[?#]/)[0].split('/').pop() || url);
  let response: Response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`${name}: could not fetch ${url} (${e instanceof Error ? e.message : e})`);
  }
  if (!response.ok) throw new Error(`${name}: ${url} answered HTTP ${response.status} ${response.statusText}`.trim());
  const announced = Number(response.headers.get('Content-Length')) || 0;
  const whole = async (bytes: Uint8Array): Promise<ArrivingPack> => ({ pack: await open(bytes, name), name, rest: Promise.resolve() });
  if (!response.body) return whole(new Uint8Array(await response.arrayBuffer()));
  const reader = response.body.getReader();

  // Until the header is in (and whenever its file_size cannot be trusted): one growing buffer.
  let buffer = new Uint8Array(announced > 0 ? announced : 1 << 20);
  let length = 0;
  const append = (chunk: Uint8Array) => {
    if (length + chunk.length > buffer.length) {
      const grown = new Uint8Array(Math.max(buffer.length * 2, length + chunk.length));
      grown.set(buffer.subarray(0, length));
      buffer = grown;
    }
    buffer.set(chunk, length);
    length += chunk.length;
    progress('downloading', announced > 0 ? Math.min(length / announced, 1) : null);
  };
  const readToEnd = async () => {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) return;
      append(value);
    }
  };

  // The header: its file_size sizes the buffer once, so that sections can be read while the rest arrives.
  while (length < kHeaderBytes) {
    const { done, value } = await reader.read();
    if (done) return whole(buffer.subarray(0, length));  // too short for a header: the reader says so
    append(value);
  }
  const fileSize = Number(new DataView(buffer.buffer).getBigUint64(H.file_size, true));
  const trusted = announced > 0 ? fileSize === announced : fileSize <= kMaxPreallocated;
  if (!trusted || fileSize < length) {
    await readToEnd();  // a size that disagrees: the whole file, for the reader's exact message
    return whole(buffer.subarray(0, length));
  }
  if (buffer.length !== fileSize) {
    try {
      const sized = new Uint8Array(fileSize);
      sized.set(buffer.subarray(0, length));
      buffer = sized;
    } catch {
      throw new Error(`${name}: out_of_memory: cannot allocate the ${fileSize} bytes its header gives`);
    }
  }

  // The table, then the drawn sections. The header and the table are checked as soon as they are in.
  let pack: Pack | null = null;
  let needed = Infinity;
  const tried = new Set<number>();  // sections decoded ahead, or that failed to
  for (;;) {
    if (!pack && length >= kHeaderBytes && tableEnd(buffer) <= length) {
      pack = await open(buffer, name);  // buffer.length === fileSize, so every check but the length is final
      needed = drawablePrefix(pack);
    }
    if (pack && length >= needed) break;
    if (pack) decodeArrived(pack, length, tried);
    const { done, value } = await reader.read();
    if (done) return whole(buffer.subarray(0, length));  // ended short: "file is N bytes but its header says M"
    if (length + value.length > fileSize) {
      append(value);
      await readToEnd();
      return whole(buffer.subarray(0, length));  // longer than file_size
    }
    append(value);
  }

  const drawn = pack;
  const rest = (async () => {
    try {
      await readToEnd();
    } catch (e) {
      throw new Error(`${name}: the download stopped at byte ${length} of ${fileSize} (${e instanceof Error ? e.message : e})`);
    }
    if (length !== fileSize || buffer.length !== fileSize) await open(buffer.subarray(0, length), name);  // throws its message
    try {
      verifyUndrawn(drawn);
    } catch (e) {
      throw new Error(`${name}: ${describeError(e)}`);
    }
  })();
  rest.catch(() => {});  // the caller awaits it; an unobserved failure must not be reported twice
  return { pack: drawn, name, rest };
}

// Decodes the drawn sections that are in, while the next ones arrive. A section that fails here
// fails again in loadScene, which reports the faults in its own order.
function decodeArrived(pack: Pack, length: number, tried: Set<number>): void {
  for (const e of pack.entries) {
    if (tried.has(e.index) || !SCENE_KINDS.has(e.kind) || e.offset + e.storedSize > length) continue;
    tried.add(e.index);
    try {
      pack.decodeAhead(e);
    } catch {
      /* reported by loadScene */
    }
  }
}

async function open(bytes: Uint8Array, name: string): Promise<Pack> {
  try {
    return await Pack.open(bytes, name);
  } catch (e) {
    throw new Error(`${name}: ${describeError(e)}`);
  }
}

export async function readFile(file: File, progress: Progress): Promise<ArrivingPack> {
  progress('reading', null);
  const pack = await open(new Uint8Array(await file.arrayBuffer()), file.name);
  const rest = Promise.resolve().then(() => {
    try {
      verifyUndrawn(pack);
    } catch (e) {
      throw new Error(`${file.name}: ${describeError(e)}`);
    }
  });
  rest.catch(() => {});
  return { pack, name: file.name, rest };
}

export function describeError(e: unknown): string {
  if (e instanceof PackError) return `${e.code}: ${e.message}`;
  if (e instanceof RangeError) return `out_of_memory: ${e.message}`;  // a typed array too large to allocate
  return e instanceof Error ? e.message : String(e);
}

export async function openScene(arriving: ArrivingPack, progress: Progress, phases?: Record<string, number>): Promise<Scene> {
  progress('decoding', null);
  await new Promise((r) => setTimeout(r, 0));  // let the page paint the stage first
  try {
    return loadScene(arriving.pack, phases);
  } catch (e) {
    throw new Error(`${arriving.name}: ${describeError(e)}`);
  }
}
