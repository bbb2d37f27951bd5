// The runtime's GLSL, embedded at build time from ../shaders (Vite's ?raw), assembled as
// runtime/src/shader_program.cpp does for GLSL ES 3.00: prelude, #defines, contract, common, stage.
import common from '../../../shaders/common.glsl?raw';
import contract from '../../../shaders/contract.glsl?raw';
import fullscreenVert from '../../../shaders/fullscreen.vert.glsl?raw';
import gradientFrag from '../../../shaders/gradient.frag.glsl?raw';
import sliceFrag from '../../../shaders/slice.frag.glsl?raw';
import volumeFrag from '../../../shaders/volume.frag.glsl?raw';

// Same text as glsl_prelude(GlslDialect::es300) in the runtime.
export const esPrelude =
  '#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler3D;\n' +
  'precision highp usampler3D;\nprecision highp usampler2D;\n';

export type Stage = 'fullscreen.vert' | 'gradient.frag' | 'slice.frag' | 'volume.frag';

export function shaderSource(stage: Stage, defines: string): string {
  let s = esPrelude + defines;
  if (!defines.includes('LIMNER_TF_2D')) s += '#define LIMNER_TF_2D 0\n';
  if (!defines.includes('LIMNER_BOUNDARY')) s += '#define LIMNER_BOUNDARY 0\n';
  if (stage === 'fullscreen.vert') return s + '#line 1\n' + fullscreenVert;
  if (stage === 'gradient.frag') return s + '#line 1\n' + gradientFrag;  // reads the volume only
  return s + '#line 1\n' + contract + '#line 1\n' + common + '#line 1\n' + (stage === 'slice.frag' ? sliceFrag : volumeFrag);
}
