#!/usr/bin/python3
"""gen_contract.py [--check]: the pack contract's numbers for the other languages, read from the
C++ headers that own them, so that no number is kept twice by hand.

Sources (each read, never edited):
  format/include/limner/pack_format.h   constants, enums, struct sizes and field offsets
                                        (its static_asserts), limits, feature bits, section kinds
  common/include/limner/result.h        error categories (Errc) and their names
  common/include/limner/exit_codes.h    the tools' exit codes and the Errc -> exit code table
  runtime/src/gpu_layout.h              the std140 "Objects" block: record, flags, slots
Outputs (committed, generated; the ctest `contract_is_fresh` fails when one is stale):
  web/src/pack/contract.ts              every number above, for the web reader and renderer
  shaders/contract.glsl                 the std140 block and its flags, for both players' shaders
--check: exit 1, naming the stale file, instead of writing.
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACK_FORMAT = ROOT / 'format/include/limner/pack_format.h'
RESULT = ROOT / 'common/include/limner/result.h'
EXIT_CODES = ROOT / 'common/include/limner/exit_codes.h'
GPU_LAYOUT = ROOT / 'runtime/src/gpu_layout.h'
TS_OUT = ROOT / 'web/src/pack/contract.ts'
GLSL_OUT = ROOT / 'shaders/contract.glsl'


def strip_comments(text):
    text = re.sub(r'/\*.*?\*/', '', text, flags=re.S)
    return re.sub(r'//[^\n]*', '', text)


def fourcc(a, b, c, d):
    return ord(a) | ord(b) << 8 | ord(c) << 16 | ord(d) << 24


def evaluate(expr, names):
    """A C++ constant expression of the forms the headers use, as a Python value."""
    e = expr.strip()
    e = re.sub(r'\b(0x[0-9A-Fa-f]+|\d+)(?:ull|ul|u|ll|l)\b', r'\1', e, flags=re.I)
    e = re.sub(r'\b(?:u?int\d+_t|size_t|char)\(', '(', e)
    e = e.replace('{', '[').replace('}', ']')
    return eval(e, {'__builtins__': {}, 'fourcc': fourcc, 'ord': ord}, names)  # noqa: S307 (our own headers)


def split_top(text, sep=','):
    parts, depth, cur = [], 0, ''
    for ch in text:
        depth += ch in '([{'
        depth -= ch in ')]}'
        if ch == sep and depth == 0:
            parts.append(cur)
            cur = ''
        else:
            cur += ch
    if cur.strip():
        parts.append(cur)
    return parts


def parse_header(path, names):
    """Constants and enumerators into `names` (in order); struct sizes and offsets."""
    text = strip_comments(path.read_text())
    order = []
    items = [(m.start(), 'const', m) for m in re.finditer(r'inline constexpr\s+[\w:]+\s+((?:[^;])+);', text)]
    items += [(m.start(), 'enum', m)
              for m in re.finditer(r'enum(?: class)?\s+(\w+)\s*(?::\s*\w+)?\s*\{([^}]*)\}', text)]
    for _, what, m in sorted(items, key=lambda t: t[0]):  # in source order: later ones use earlier ones
        if what == 'const':
            for decl in split_top(m.group(1)):
                n = re.match(r'\s*(k\w+)(\[[^\]]*\])*\s*=\s*(.+)', decl, re.S)
                if n:
                    names[n.group(1)] = evaluate(n.group(3), names)
                    order.append(n.group(1))
            continue
        value = -1
        for item in split_top(m.group(2)):
            n = re.match(r'\s*(\w+)\s*(?:=\s*(.+))?', item, re.S)
            if not n:
                continue
            value = evaluate(n.group(2), names) if n.group(2) else value + 1
            names[n.group(1)] = value
            order.append(n.group(1))
    layouts = {}
    for m in re.finditer(r'static_assert\(sizeof\((\w+)\)\s*==\s*(\d+)\)', text):
        layouts.setdefault(m.group(1), {})['size'] = int(m.group(2))
    for m in re.finditer(r'static_assert\(offsetof\((\w+),\s*(\w+)\)\s*==\s*(\d+)\)', text):
        layouts.setdefault(m.group(1), {}).setdefault('fields', {})[m.group(2)] = int(m.group(3))
    return order, layouts


def errc_table():
    text = strip_comments(RESULT.read_text())
    body = re.search(r'enum class Errc[^{]*\{([^}]*)\}', text).group(1)
    errc = {}
    for item in split_top(body):
        n = re.match(r'\s*(\w+)\s*=\s*(\d+)', item)
        if n:
            errc[n.group(1)] = int(n.group(2))
    exits = strip_comments(EXIT_CODES.read_text())
    codes = {m.group(1): int(m.group(2)) for m in re.finditer(r'constexpr int (kExit\w+) = (\d+);', exits)}
    mapping, pending = {}, []
    for m in re.finditer(r'case Errc::(\w+):(?:\s*return (kExit\w+);)?', exits):
        pending.append(m.group(1))
        if m.group(2):
            for name in pending:
                mapping[name] = codes[m.group(2)]
            pending = []
    missing = sorted(set(errc) - set(mapping))
    if missing:
        sys.exit(f'gen_contract: {EXIT_CODES}: no exit code for Errc {missing}')
    return errc, codes, mapping


def gpu_block():
    text = strip_comments(GPU_LAYOUT.read_text())
    names = {}
    order, layouts = parse_header(GPU_LAYOUT, names)
    body = re.search(r'struct GpuObject\s*\{([^}]*)\}', text).group(1)
    fields = []
    for m in re.finditer(r'(float|int32_t)\s+(\w+)\[4\];', body):
        fields.append(('vec4' if m.group(1) == 'float' else 'ivec4', m.group(2)))
    return names, order, layouts, fields


def ts_value(v):
    if isinstance(v, list):
        return '[' + ', '.join(ts_value(x) for x in v) + ']'
    if isinstance(v, str):
        return str(ord(v))
    return str(v)


def make_ts():
    names = {}
    order, layouts = parse_header(PACK_FORMAT, names)
    errc, exit_codes, exit_of = errc_table()
    gnames, gorder, glayouts, gfields = gpu_block()
    out = ['// Generated by format/contract/gen_contract.py from the C++ headers that own these numbers',
           '// (format/include/limner/pack_format.h, common/include/limner/result.h and exit_codes.h,',
           '// runtime/src/gpu_layout.h). Do not edit: change the header, then run the script.', '',
           '// ---- pack_format.h: constants and enumerators ----']
    seen = set()
    for n in order:
        if n in seen:
            continue
        seen.add(n)
        v = names[n]
        if isinstance(v, list):
            out.append(f'export const {n} = {ts_value(v)} as const;')
        else:
            out.append(f'export const {n} = {ts_value(v)};')
    out.append('')
    out.append('// ---- pack_format.h: on-disk records (their static_asserts): size and field byte offsets ----')
    for struct, lay in layouts.items():
        fields = ', '.join(f'{f}: {o}' for f, o in lay.get('fields', {}).items())
        out.append(f'export const {struct} = {{ size: {lay.get("size", 0)}, {fields} }} as const;')
    out.append('')
    out.append('// ---- result.h and exit_codes.h: error categories, their names and the tools\' exit codes ----')
    out.append('export const Errc = { ' + ', '.join(f'{k}: {v}' for k, v in errc.items()) + ' } as const;')
    out.append('export type ErrcName = keyof typeof Errc;')
    for k, v in exit_codes.items():
        out.append(f'export const {k} = {v};')
    out.append('export const EXIT_CODE_OF: Record<ErrcName, number> = { ' +
               ', '.join(f'{k}: {v}' for k, v in exit_of.items()) + ' };')
    out.append('')
    out.append('// ---- gpu_layout.h: the std140 "Objects" block (shaders/contract.glsl declares it) ----')
    for n in gorder:
        out.append(f'export const {n} = {gnames[n]};')
    lay = glayouts['GpuObject']
    fields = ', '.join(f'{f}: {o}' for f, o in lay.get('fields', {}).items())
    out.append(f'export const GpuObject = {{ size: {lay["size"]}, {fields} }} as const;')
    return '\n'.join(out) + '\n'


def make_glsl():
    gnames, gorder, glayouts, gfields = gpu_block()
    out = ['// Generated by format/contract/gen_contract.py from runtime/src/gpu_layout.h (the C++ mirror,',
           '// whose offsets tests/runtime/test_std140.cpp checks against the GL compiler). Do not edit.',
           '// Both players put it before common.glsl.']
    for n in gorder:
        if n.startswith('kGpu'):
            macro = 'LIMNER_' + re.sub(r'(?<!^)(?=[A-Z])', '_', n[1:]).upper()
            out.append(f'#define {macro} {gnames[n]}')
    out.append('')
    out.append('// std140: one 64-byte record per object.')
    out.append('struct ObjectGpu {')
    for t, n in gfields:
        out.append(f'  {t} {n};')
    out.append('};')
    out.append('layout(std140) uniform Objects {')
    out.append('  ObjectGpu objects[LIMNER_GPU_OBJECT_SLOTS];')
    out.append('};')
    return '\n'.join(out) + '\n'


def main():
    check = '--check' in sys.argv[1:]
    stale = []
    for path, text in ((TS_OUT, make_ts()), (GLSL_OUT, make_glsl())):
        if check:
            if not path.exists() or path.read_text() != text:
                stale.append(str(path.relative_to(ROOT)))
        elif not path.exists() or path.read_text() != text:
            path.write_text(text)
            print(f'gen_contract: wrote {path.relative_to(ROOT)}')
    if stale:
        print('gen_contract: stale (run format/contract/gen_contract.py): ' + ', '.join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
