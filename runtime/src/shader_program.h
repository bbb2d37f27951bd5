// Builds GL programs from the embedded GLSL (shaders/*.glsl) with a version prelude, so the
// same sources compile as GLSL 3.30 core or GLSL ES 3.00.
#pragma once

#include <string>
#include <unordered_map>

#include "gl.h"
#include "limner/result.h"

namespace limner::rt {

enum class GlslDialect { core330, es300 };
std::string glsl_prelude(GlslDialect dialect);

// Full source of a stage: prelude + defines + (contract.glsl and common.glsl for the slice and
// volume stages) + the stage file.
// `defines` are "#define NAME VALUE" lines; LIMNER_TF_2D defaults to 0 (1D opacity tables).
std::string shader_source(GlslDialect dialect, const char* stage_name, const std::string& defines = "");

class Program {
 public:
  Program() = default;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  ~Program();
  // Compiles and links; errors carry the GLSL info log.
  static Result<GLuint> build(const std::string& vertex, const std::string& fragment, const std::string& name);
  Status create(const char* vertex_stage, const char* fragment_stage, const std::string& defines = "");
  GLuint id() const { return id_; }
  GLint uniform(const char* name);  // cached location (-1 when the compiler removed it)

 private:
  GLuint id_ = 0;
  std::unordered_map<std::string, GLint> locations_;
};

}  // namespace limner::rt
