// packInfo(): the JSON object `limner-play info PACK --json` prints (runtime/tool/cmd_info.cpp
// describe()), built from the header, the table and the section views, with the same keys in
// the same order and the same error texts for a section whose view fails.
//
// Keys: every key the C++ tool writes is written. Two differ by construction:
//   - "path" is the pack's name (Pack.name), where the tool prints the path it was given;
//   - numbers are JS numbers: u64 fields are exact (the reader refuses sizes above 2^53), floats
//     are the float32 values as doubles, as nlohmann-json prints them; META's own integers above
//     2^53 (none are written by the baker) would lose precision in JSON.parse here as in any JS.
import { elementName, FEATURE_ATLAS_GUTTER, FEATURE_METRIC_LOOKUP, FEATURE_OBJECT_MASKS, FEATURE_OBLIQUE_TILING, FEATURE_VOLUME_OFFSET, FEATURE_DERIVED_GRADIENTS, FEATURE_ZSTD, KNOWN_FEATURES, cubeCount, cubeFaces } from './format';
import { PackError } from './errors';
import type { Pack, SectionEntry } from './reader';
import { ObjectFlags, readAtlas, readObjectTable, readTiling } from './sections';
import { hex64 } from './util';
import { readViewsResult } from './views';

function featuresJson(bits: bigint): string[] {
  const names: string[] = [];
  if (bits & FEATURE_ZSTD) names.push('zstd');
  if (bits & FEATURE_ATLAS_GUTTER) names.push('atlas-gutter');
  if (bits & FEATURE_OBJECT_MASKS) names.push('object-masks');
  if (bits & FEATURE_OBLIQUE_TILING) names.push('oblique-tiling');
  if (bits & FEATURE_METRIC_LOOKUP) names.push('metric-lookup');
  if (bits & FEATURE_VOLUME_OFFSET) names.push('volume-offset');
  if (bits & FEATURE_DERIVED_GRADIENTS) names.push('derived-gradients');
  const rest = bits & ~KNOWN_FEATURES;
  if (rest) names.push('0x' + hex64(rest));
  return names;
}

function codecName(c: number): string {
  return c === 0 ? 'none' : c === 1 ? 'zstd' : 'unknown';
}

function sectionJson(e: SectionEntry, index: number): object {
  return {
    index,
    kind: e.kind,
    id: e.id,
    codec: codecName(e.codec),
    element_type: elementName(e.elementType),
    channels: e.channels,
    dims: e.dims.slice(0, Math.min(e.rank, 4)),
    spacing: [...e.spacing],
    value_range: [...e.valueRange],
    params: [...e.params],
    offset: e.offset,
    stored_size: e.storedSize,
    raw_size: e.rawSize,
    checksum: hex64(e.checksum),
  };
}

function errorText(err: unknown): string {
  if (err instanceof PackError) return err.message;
  throw err;
}

/** The description `limner-play info --json` prints for a pack that opens. */
export function packInfo(p: Pack): object {
  const out: Record<string, unknown> = {
    path: p.name,
    format_version: `${p.versionMajor}.${p.versionMinor}`,
    version_major: p.versionMajor,
    version_minor: p.versionMinor,
    file_size: p.fileSize,
    header_size: p.headerSize,
    entry_size: p.entrySize,
    section_count: p.sectionCount,
    table_offset: p.tableOffset,
    required_features: featuresJson(p.requiredFeatures),
    optional_features: featuresJson(p.optionalFeatures),
    sections: p.entries.map((e, i) => sectionJson(e, i)),
  };
  // The views check what they read; a section that fails is described by its error.
  const unverified = { verify: false }; // info reads, validate verifies
  let colours = 2;
  if (p.find('ATLS')) {
    try {
      const a = readAtlas(p, null, unverified)!;
      out.atlas = { slot_size: a.slotSize, sets: a.setCount, colours: a.colours, layers_per_set: a.layersPerSet, gutter: a.gutter, dims: a.dims };
      colours = a.colours;
    } catch (err) {
      out.atlas = { error: errorText(err) };
    }
  }
  if (p.find('TILE')) {
    try {
      const t = readTiling(p, null, unverified)!;
      colours = t.colours;
      out.tiling = { dims: t.dims, colours, cube_count: cubeCount(colours), seed: t.seed, oblique: t.oblique, metric_lookup: t.metric, faces_match: true };
    } catch (err) {
      out.tiling = { error: errorText(err) };
    }
  }
  if (p.find('VIEW')) {
    const r = readViewsResult(p);
    if (r.kind === 'views') out.views = r.views.map((v) => ({ name: v.name, mode: v.mode }));
    else if (r.kind === 'error') out.views_error = r.message;
  }
  const cubes = [];
  for (let i = 0; i < cubeCount(colours); ++i) {
    const f = cubeFaces(i, colours);
    cubes.push({ index: i, '-x': f.negX, '+x': f.posX, '-y': f.negY, '+y': f.posY, '-z': f.negZ, '+z': f.posZ });
  }
  out.cube_faces = { colours, cubes };
  if (p.find('OBJS')) {
    try {
      const table = readObjectTable(p, unverified)!;
      out.objects = table.records.map((o) => ({
        label: o.label,
        name: o.name,
        flags: o.flags,
        visible: Boolean(o.flags & ObjectFlags.visible),
        by_value_range: Boolean(o.flags & ObjectFlags.byValueRange),
        has_cubes: Boolean(o.flags & ObjectFlags.hasCubes),
        value_range: [o.valueMin, o.valueMax],
        render_scale: o.renderScale,
        ambient: o.ambient,
        diffuse: o.diffuse,
        opacity: o.opacity,
        silhouette_rgb: [...o.silhouetteRgb],
        silhouette_strength: o.silhouetteStrength,
        atlas_set: o.atlasSet,
        cube_size: o.cubeSize,
        opacity_tf: o.opacityTf,
        texture_source: o.textureSource,
        input_hash: hex64(o.inputHash),
      }));
      out.object_record_size = table.recordSize;
    } catch (err) {
      out.objects_error = errorText(err);
    }
  }
  const meta = p.find('META');
  if (meta) {
    const data = p.decode(meta, { verify: false }); // a META that does not decode fails the whole description
    try {
      out.meta = JSON.parse(new TextDecoder('utf-8', { fatal: true }).decode(data));
    } catch {
      out.meta_error = 'META is not valid JSON';
    }
  }
  return out;
}

