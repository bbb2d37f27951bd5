#include "gradient_pass.h"

#include <string>

#include "shader_program.h"

namespace limner::rt {
namespace {

// What the pass changes, put back on every return.
struct SavedState {
  GLint framebuffer = 0, program = 0, vertex_array = 0, active_unit = 0, texture = 0;
  GLint viewport[4] = {0, 0, 0, 0};
  GLboolean blend = GL_FALSE, depth = GL_FALSE, scissor = GL_FALSE;
  SavedState() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
    glGetIntegerv(GL_CURRENT_PROGRAM, &program);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vertex_array);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active_unit);
    glActiveTexture(GL_TEXTURE0);
    glGetIntegerv(GL_TEXTURE_BINDING_3D, &texture);
    glGetIntegerv(GL_VIEWPORT, viewport);
    blend = glIsEnabled(GL_BLEND), depth = glIsEnabled(GL_DEPTH_TEST), scissor = glIsEnabled(GL_SCISSOR_TEST);
  }
  ~SavedState() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(framebuffer));
    // A program deleted while current lives until it is replaced: ours replaced it.
    glUseProgram(glIsProgram(GLuint(program)) ? GLuint(program) : 0);
    glBindVertexArray(GLuint(vertex_array));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_3D, GLuint(texture));
    glActiveTexture(GLenum(active_unit));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    auto set = [](GLenum cap, GLboolean on) { on ? glEnable(cap) : glDisable(cap); };
    set(GL_BLEND, blend), set(GL_DEPTH_TEST, depth), set(GL_SCISSOR_TEST, scissor);
  }
};

}  // namespace

Status derive_gradients(const GradientPassInput& in) {
  const SavedState saved;
  Program program;
  if (auto st = program.create("fullscreen.vert", "gradient.frag"); !st) return st;
  GLuint framebuffer = 0, vertex_array = 0;
  glGenFramebuffers(1, &framebuffer);
  glGenVertexArrays(1, &vertex_array);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
  glBindVertexArray(vertex_array);
  glUseProgram(program.id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_3D, in.volume);
  glUniform1i(program.uniform("u_volume"), 0);
  glUniform2f(program.uniform("u_value_scale_bias"), in.value_scale, in.value_bias);
  glUniform3i(program.uniform("u_volume_size"), GLint(in.dims[0]), GLint(in.dims[1]), GLint(in.dims[2]));
  glUniform3f(program.uniform("u_inv_spacing"), 1.0f / in.spacing[0], 1.0f / in.spacing[1], 1.0f / in.spacing[2]);
  glViewport(0, 0, GLsizei(in.dims[0]), GLsizei(in.dims[1]));
  glDisable(GL_BLEND), glDisable(GL_DEPTH_TEST), glDisable(GL_SCISSOR_TEST);
  const GLint layer = program.uniform("u_layer");
  Status result;
  for (uint32_t z = 0; z < in.dims[2]; ++z) {
    glFramebufferTextureLayer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, in.gradient, 0, GLint(z));
    if (z == 0 && glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      result = make_error(Errc::gl_error,
                          "this GL cannot draw into an RGBA8 3D texture layer, which deriving the "
                          "gradients needs");
      break;
    }
    glUniform1i(layer, GLint(z));
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glDeleteFramebuffers(1, &framebuffer);
  glDeleteVertexArrays(1, &vertex_array);
  if (result) {
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
      result = make_error(e == GL_OUT_OF_MEMORY ? Errc::out_of_memory : Errc::gl_error,
                          "OpenGL error " + std::to_string(e) + " while deriving the gradients");
  }
  return result;
}

}  // namespace limner::rt
