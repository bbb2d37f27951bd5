// A small strict JSON parser (RFC 8259) for the VIEW schema: it keeps what JSON.parse loses and
// the reference parser (nlohmann-json) sees: whether a number was written as an integer, and its
// text. Objects keep the last value of a repeated key, as nlohmann-json does.
export type Json =
  | { t: 'null' }
  | { t: 'bool'; v: boolean }
  | { t: 'num'; v: number; int: boolean; text: string }
  | { t: 'str'; v: string }
  | { t: 'arr'; v: Json[] }
  | { t: 'obj'; v: Map<string, Json> };

export class JsonSyntaxError extends Error {}

export function parseJson(text: string): Json {
  let i = 0;
  const fail = (what: string): never => {
    throw new JsonSyntaxError(`${what} at character ${i}`);
  };
  const ws = () => {
    while (i < text.length) {
      const c = text.charCodeAt(i);
      if (c === 0x20 || c === 0x09 || c === 0x0a || c === 0x0d) ++i;
      else break;
    }
  };
  const value = (depth: number): Json => {
    if (depth > 512) fail('nesting too deep');
    ws();
    const c = text[i];
    if (c === '{') {
      ++i;
      const m = new Map<string, Json>();
      ws();
      if (text[i] === '}') return ++i, { t: 'obj', v: m };
      for (;;) {
        ws();
        if (text[i] !== '"') fail('expected a string key');
        const k = string();
        ws();
        if (text[i] !== ':') fail("expected ':'");
        ++i;
        m.set(k, value(depth + 1));
        ws();
        if (text[i] === ',') { ++i; continue; }
        if (text[i] === '}') return ++i, { t: 'obj', v: m };
        fail("expected ',' or '}'");
      }
    }
    if (c === '[') {
      ++i;
      const a: Json[] = [];
      ws();
      if (text[i] === ']') return ++i, { t: 'arr', v: a };
      for (;;) {
        a.push(value(depth + 1));
        ws();
        if (text[i] === ',') { ++i; continue; }
        if (text[i] === ']') return ++i, { t: 'arr', v: a };
        fail("expected ',' or ']'");
      }
    }
    if (c === '"') return { t: 'str', v: string() };
    if (text.startsWith('true', i)) return (i += 4), { t: 'bool', v: true };
    if (text.startsWith('false', i)) return (i += 5), { t: 'bool', v: false };
    if (text.startsWith('null', i)) return (i += 4), { t: 'null' };
    const m = /^-?(?:0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?/.exec(text.slice(i, i + 400));
    if (!m || m[0].length === 0) return fail('unexpected input');
    i += m[0].length;
    const numText = m[0];
    const isInt = m[1] === undefined && m[2] === undefined;
    // nlohmann-json: an integer that fits neither int64 nor uint64 is a float.
    let int = isInt;
    if (isInt) {
      const b = BigInt(numText);
      int = b >= -(1n << 63n) && b < 1n << 64n;
    }
    const v = Number(numText);
    if (!int && !Number.isFinite(Math.fround(v))) fail(`number overflow parsing '${numText}'`);
    return { t: 'num', v, int, text: numText };
  };
  const string = (): string => {
    ++i; // opening quote
    let out = '';
    for (;;) {
      if (i >= text.length) fail('unterminated string');
      const c = text.charCodeAt(i);
      if (c === 0x22) { ++i; break; }
      if (c < 0x20) fail('control character in a string');
      if (c === 0x5c) {
        const e = text[i + 1];
        i += 2;
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            const hex = (at: number) => {
              const h = text.slice(at, at + 4);
              if (!/^[0-9a-fA-F]{4}$/.test(h)) fail('bad \\u escape');
              return parseInt(h, 16);
            };
            const u = hex(i);
            i += 4;
            if (u >= 0xd800 && u <= 0xdbff) {
              if (text[i] !== '\\' || text[i + 1] !== 'u') fail('lone surrogate');
              const lo = hex(i + 2);
              if (lo < 0xdc00 || lo > 0xdfff) fail('lone surrogate');
              i += 6;
              out += String.fromCharCode(u, lo);
            } else if (u >= 0xdc00 && u <= 0xdfff) {
              fail('lone surrogate');
            } else out += String.fromCharCode(u);
            break;
          }
          default: fail('bad escape');
        }
        continue;
      }
      out += text[i];
      ++i;
    }
    return out;
  };
  const v = value(0);
  ws();
  if (i !== text.length) fail('unexpected input after the value');
  return v;
}

/** nlohmann-json's dump() of a number or other scalar, as messages quote it. */
export function dumpJson(j: Json): string {
  switch (j.t) {
    case 'null': return 'null';
    case 'bool': return String(j.v);
    case 'num': return j.int ? BigInt(j.text).toString() : String(Math.fround(j.v));
    case 'str': return JSON.stringify(j.v);
    case 'arr': return '[' + j.v.map(dumpJson).join(',') + ']';
    case 'obj': return '{' + [...j.v].map(([k, v]) => JSON.stringify(k) + ':' + dumpJson(v)).join(',') + '}';
  }
}
