// The GLSL "Objects" block (shaders/common.glsl) and the C++ GpuObject (gpu_layout.h) must agree
// on every offset: the GL compiler's std140 offsets are compared with offsetof.
#include <cstddef>

#include "gl.h"
#include "gl_env.h"
#include "gpu_layout.h"
#include "shader_program.h"

namespace limner::test {
namespace {

TEST(Std140, ObjectBlockOffsetsMatchTheCppStruct) {
  ASSERT_NE(gl_context(8, 8), nullptr);
  for (const char* stage : {"slice.frag", "volume.frag"}) {
    rt::Program program;
    ASSERT_TRUE(program.create("fullscreen.vert", stage).ok());
    const GLuint id = program.id();
    const GLuint block = glGetUniformBlockIndex(id, "Objects");
    ASSERT_NE(block, GL_INVALID_INDEX);
    GLint size = 0;
    glGetActiveUniformBlockiv(id, block, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
    EXPECT_EQ(size_t(size), sizeof(rt::GpuObjectBlock)) << stage;

    const char* names[] = {"objects[0].silhouette", "objects[0].shading",    "objects[0].extra",
                           "objects[0].info",       "objects[1].silhouette", "objects[255].info"};
    const size_t expected[] = {offsetof(rt::GpuObject, silhouette),
                               offsetof(rt::GpuObject, shading),
                               offsetof(rt::GpuObject, extra),
                               offsetof(rt::GpuObject, info),
                               sizeof(rt::GpuObject) + offsetof(rt::GpuObject, silhouette),
                               255 * sizeof(rt::GpuObject) + offsetof(rt::GpuObject, info)};
    GLuint indices[6];
    glGetUniformIndices(id, 6, names, indices);
    for (int i = 0; i < 6; ++i) {
      ASSERT_NE(indices[i], GL_INVALID_INDEX) << names[i];
      GLint offset = -1, in_block = -1;
      glGetActiveUniformsiv(id, 1, &indices[i], GL_UNIFORM_OFFSET, &offset);
      glGetActiveUniformsiv(id, 1, &indices[i], GL_UNIFORM_BLOCK_INDEX, &in_block);
      EXPECT_EQ(size_t(offset), expected[i]) << stage << " " << names[i];
      EXPECT_EQ(GLuint(in_block), block) << names[i];
    }
  }
}

}  // namespace
}  // namespace limner::test
