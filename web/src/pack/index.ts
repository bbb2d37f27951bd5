// The pack reader of the web player: an independent reader of format/SPEC.md.
export { PackError, type ErrorCode } from './errors';
export { Pack, type SectionEntry } from './reader';
export {
  ObjectFlags, readAtlas, readBoundary, readBricks, readGradients, readLabels, readObjects, readObjectTable, readOpacity,
  readTiling, readVolume, checkVolumeValues,
  type AtlasView, type BrickView, type ObjectRecord, type OpacityView, type TilingView, type ViewOptions, type VolumeView,
} from './sections';
export { parseViews, readViews, readViewsResult, type NamedView, type ViewsResult } from './views';
export { packInfo } from './info';
export { cubeFaces, cubeCount, atlasLayers, brickGridDims, READER_VERSION, OBLIQUE_TILING, OBLIQUE_TILING_DENOMINATOR, lookupAxisScale } from './format';
