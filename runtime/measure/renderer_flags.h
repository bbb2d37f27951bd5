// Switches of the renderer for the project's measurements and comparisons (benches, tests): each
// turns one technique off or writes a measurement image. Not part of the C API: the installed
// limner.h reserves limner_renderer_options.flags for them and documents 0. Not installed:
// benches and tests get it from the limner_renderer_flags target.
#pragma once

enum {
  LIMNER_RENDERER_NO_EMPTY_SPACE_SKIPPING = 1u << 0, /* march every sample */
  LIMNER_RENDERER_NO_EARLY_TERMINATION = 1u << 1,
  /* objects by the nearest voxel's label even where the pack has a BNDY boundary field (smooth
   * outlines); renders exactly as a pack without the field */
  LIMNER_RENDERER_NEAREST_OBJECTS = 1u << 2,
  /* slice mode writes the object at each pixel (index + 1, 0 none) into red as value / 255,
   * green and blue 0 */
  LIMNER_RENDERER_OBJECT_IDS = 1u << 3,
  /* the 1.0 cube lookup, half a texel inside each cube, even where the atlas has gutters (which
   * let filtering cross cube faces as the tiling does) */
  LIMNER_RENDERER_CLAMP_CUBES = 1u << 4,
  /* one per speed-up of the volume ray march (bench/render times each): every step u_step
   * long, even through samples below any shown object's opacity */
  LIMNER_RENDERER_FIXED_STEP = 1u << 5,
  /* every ray starts on the volume's face (no per-pixel start offset): regular ray-march banding */
  LIMNER_RENDERER_NO_JITTER = 1u << 6,
  /* the tiling's cube index fetched at every sample, not once per tiling cell */
  LIMNER_RENDERER_NO_LOOKUP_CACHE = 1u << 7,
  /* bit 8 is retired (a historical termination baseline) */
  /* the first surface a ray finds taken where the jittered sample grid hits it, not found again
   * at a quarter step (a fine crosshatch on close-ups and cut faces) */
  LIMNER_RENDERER_NO_ENTRY_REFINEMENT = 1u << 9,
  /* the shading gradient computed at every sample from the volume (six more fetches), not read
   * from the gradient texture (stored in the pack or derived once at load) */
  LIMNER_RENDERER_SHADER_GRADIENTS = 1u << 10
};
