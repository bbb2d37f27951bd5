#include "shader_program.h"

#include <cstring>
#include <vector>

#include "program_cache.h"
#include "shaders_embedded.h"

namespace limner::rt {

std::string glsl_prelude(GlslDialect dialect) {
  if (dialect == GlslDialect::core330) return "#version 330 core\n";
  return "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler3D;\n"
         "precision highp usampler3D;\nprecision highp usampler2D;\n";
}

std::string shader_source(GlslDialect dialect, const char* stage_name, const std::string& defines) {
  std::string s = glsl_prelude(dialect);
  s += defines;
  if (defines.find("LIMNER_TF_2D") == std::string::npos) s += "#define LIMNER_TF_2D 0\n";
  if (defines.find("LIMNER_BOUNDARY") == std::string::npos) s += "#define LIMNER_BOUNDARY 0\n";
  const std::string name = stage_name;
  if (name == "fullscreen.vert") return s + "#line 1\n" + shaders::fullscreen_vert;
  if (name == "gradient.frag") return s + "#line 1\n" + shaders::gradient_frag;  // reads the volume only
  s += "#line 1\n";
  s += shaders::contract;  // the Objects block (generated from gpu_layout.h)
  s += "#line 1\n";
  s += shaders::common;
  s += "#line 1\n";
  if (name == "slice.frag")
    s += shaders::slice_frag;
  else if (name == "volume.frag")
    s += shaders::volume_frag;
  return s;
}

namespace {

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program)
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(size_t(length > 0 ? length : 1) + 1, '\0');
  if (is_program)
    glGetProgramInfoLog(object, GLsizei(log.size()), nullptr, log.data());
  else
    glGetShaderInfoLog(object, GLsizei(log.size()), nullptr, log.data());
  return log.data();
}

Result<GLuint> compile(GLenum stage, const std::string& source, const std::string& name) {
  GLuint shader = glCreateShader(stage);
  if (!shader) return make_error(Errc::gl_error, "glCreateShader failed for " + name);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::string log = info_log(shader, false);
    glDeleteShader(shader);
    return make_error(Errc::gl_error, "GLSL compile error in " + name + ":\n" + log);
  }
  return shader;
}

}  // namespace

Result<GLuint> Program::build(const std::string& vertex, const std::string& fragment, const std::string& name) {
  auto vs = compile(GL_VERTEX_SHADER, vertex, name + " (vertex)");
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, fragment, name + " (fragment)");
  if (!fs) {
    glDeleteShader(*vs);
    return fs.error();
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, *vs);
  glAttachShader(program, *fs);
  glProgramParameteri(program, GL_PROGRAM_BINARY_RETRIEVABLE_HINT, GL_TRUE);  // for the program cache
  glLinkProgram(program);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::string log = info_log(program, true);
    glDeleteProgram(program);
    return make_error(Errc::gl_error, "GLSL link error in " + name + ":\n" + log);
  }
  return program;
}

Status Program::create(const char* vertex_stage, const char* fragment_stage, const std::string& defines) {
  const std::string vertex = shader_source(GlslDialect::core330, vertex_stage, defines);
  const std::string fragment = shader_source(GlslDialect::core330, fragment_stage, defines);
  if (GLuint cached = load_cached_program(vertex, fragment)) {
    id_ = cached;
    return {};
  }
  auto p = build(vertex, fragment, std::string(fragment_stage) + ".glsl");
  if (!p) return p.error();
  id_ = *p;
  store_cached_program(id_, vertex, fragment);
  return {};
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

GLint Program::uniform(const char* name) {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint loc = glGetUniformLocation(id_, name);
  locations_.emplace(name, loc);
  return loc;
}

}  // namespace limner::rt
