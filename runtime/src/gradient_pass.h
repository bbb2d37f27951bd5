// GRAD derived at load (format/SPEC.md "GRAD", SVOL params[1] = 1): a render-to-texture pass
// over the gradient texture's z layers, reading the volume texture as uploaded.
#pragma once

#include <array>

#include "gl.h"
#include "limner/result.h"

namespace limner::rt {

struct GradientPassInput {
  GLuint volume = 0;    // the volume texture (R8 or R16), bound to no unit in particular
  GLuint gradient = 0;  // RGBA8, allocated with the volume's dims; every texel is written
  std::array<uint32_t, 3> dims{};
  std::array<float, 3> spacing{1, 1, 1};
  float value_scale = 1, value_bias = 0;  // texel -> normalised value, as the render shaders take it
};

// Leaves the caller's framebuffer, viewport, program and vertex array bound as they were.
Status derive_gradients(const GradientPassInput& in);

}  // namespace limner::rt
