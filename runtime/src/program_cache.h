// A cache of linked GL program binaries under the user's cache directory, keyed by the driver
// (GL_VENDOR, GL_RENDERER, GL_VERSION) and the full shader sources, so a second start skips the
// GLSL compile and link. Drivers often cache too (Mesa: ~/.cache/mesa_shader_cache); this one
// works where theirs is off or absent. LIMNER_PROGRAM_CACHE=off disables it; any other value is
// the directory to use (default $XDG_CACHE_HOME/limner/programs, else ~/.cache/limner/programs).
#pragma once

#include <string>

#include "gl.h"

namespace limner::rt {

// A linked program from the cache, or 0 (no entry, disabled, or the driver refused the binary).
GLuint load_cached_program(const std::string& vertex, const std::string& fragment);
// Stores a linked program; failures are silent (the cache is an optimisation only).
void store_cached_program(GLuint program, const std::string& vertex, const std::string& fragment);

}  // namespace limner::rt
