// GRAD derived at load: the GPU pass against the format's reference (compute_gradients) on every
// SVOL element type, on anisotropic voxels and a one-voxel axis; the pictures of a pack that
// derives its gradients against the same pack with GRAD stored.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gl_env.h"
#include "gradient_pass.h"
#include "limner/pack_gpu.h"
#include "renderer_flags.h"

namespace limner::test {
namespace {

struct Case {
  const char* name;
  std::array<uint32_t, 3> dims;
  std::array<float, 3> spacing;
  uint8_t element_type;
  int32_t offset;
};

// A smooth field with fine ripples and flat runs (zero gradients), as the element type stores it.
std::vector<std::byte> field(const Case& c, float& lo, float& hi) {
  const size_t n = size_t(c.dims[0]) * c.dims[1] * c.dims[2];
  std::vector<float> v(n);
  for (uint32_t z = 0; z < c.dims[2]; ++z)
    for (uint32_t y = 0; y < c.dims[1]; ++y)
      for (uint32_t x = 0; x < c.dims[0]; ++x) {
        const float r = std::sin(0.35f * x + 0.2f * y) * std::cos(0.27f * z + 0.1f * x) + 0.3f * std::sin(1.7f * y);
        v[(size_t(z) * c.dims[1] + y) * c.dims[0] + x] = x < 3 ? 0.0f : r;  // x < 3: flat
      }
  std::vector<std::byte> out(n * pack::element_size(c.element_type));
  lo = 1e30f, hi = -1e30f;
  for (size_t i = 0; i < n; ++i) {
    float value = v[i];
    if (c.element_type == pack::kElemU8) {
      const uint8_t s = uint8_t(std::lround(120 + 100 * value));
      std::memcpy(&out[i], &s, 1);
      value = float(s + c.offset);
    } else if (c.element_type == pack::kElemU16) {  // HU-like: a range of thousands, steps of 1
      const uint16_t s = uint16_t(std::lround(1500 + 1400 * value));
      std::memcpy(&out[2 * i], &s, 2);
      value = float(s + c.offset);
    } else {
      std::memcpy(&out[4 * i], &value, 4);
    }
    lo = std::min(lo, value), hi = std::max(hi, value);
  }
  return out;
}

// The volume texture as the renderer uploads it, the pass, and the gradient texture read back.
std::vector<uint8_t> derived_on_gpu(const Case& c, const StoredVolume& v) {
  const uint64_t voxels = v.voxel_count();
  GLuint textures[2];
  glGenTextures(2, textures);
  glBindTexture(GL_TEXTURE_3D, textures[0]);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);  // complete without mipmaps, as uploaded
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const double range = double(v.value_max) - v.value_min;
  float scale = 1, bias = 0;
  std::vector<uint16_t> norm;
  if (c.element_type == pack::kElemU8) {
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R8, GLsizei(c.dims[0]), GLsizei(c.dims[1]), GLsizei(c.dims[2]), 0, GL_RED,
                 GL_UNSIGNED_BYTE, v.bytes.data());
    scale = float(255.0 / range), bias = float((double(v.value_offset) - v.value_min) / range);
  } else if (c.element_type == pack::kElemU16) {
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R16, GLsizei(c.dims[0]), GLsizei(c.dims[1]), GLsizei(c.dims[2]), 0, GL_RED,
                 GL_UNSIGNED_SHORT, v.bytes.data());
    scale = float(65535.0 / range), bias = float((double(v.value_offset) - v.value_min) / range);
  } else {  // f32: the scene normalises it to u16 on the CPU
    norm = normalised_values(v);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R16, GLsizei(c.dims[0]), GLsizei(c.dims[1]), GLsizei(c.dims[2]), 0, GL_RED,
                 GL_UNSIGNED_SHORT, norm.data());
  }
  glBindTexture(GL_TEXTURE_3D, textures[1]);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, GLsizei(c.dims[0]), GLsizei(c.dims[1]), GLsizei(c.dims[2]), 0, GL_RGBA,
               GL_UNSIGNED_BYTE, nullptr);
  // The caller's framebuffer and viewport survive the pass.
  GLuint mine = 0, colour = 0;
  glGenFramebuffers(1, &mine);
  glGenRenderbuffers(1, &colour);
  glBindRenderbuffer(GL_RENDERBUFFER, colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 4, 4);
  glBindFramebuffer(GL_FRAMEBUFFER, mine);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
  glViewport(1, 2, 3, 4);
  const Status st = rt::derive_gradients({textures[0], textures[1], c.dims, c.spacing, scale, bias});
  EXPECT_TRUE(st.ok()) << st.error().message;
  GLint bound = 0, viewport[4] = {};
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(GLuint(bound), mine);
  EXPECT_EQ(viewport[0] + viewport[1] + viewport[2] + viewport[3], 1 + 2 + 3 + 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &mine);
  glDeleteRenderbuffers(1, &colour);
  std::vector<uint8_t> out(voxels * 4);
  glBindTexture(GL_TEXTURE_3D, textures[1]);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTexImage(GL_TEXTURE_3D, 0, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
  glDeleteTextures(2, textures);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  return out;
}

TEST(GradientPass, MatchesTheFormatsReferenceOnEveryElementType) {
  ASSERT_NE(gl_context(8, 8), nullptr);
  const Case cases[] = {
      {"u8, cubic voxels", {37, 29, 11}, {1, 1, 1}, pack::kElemU8, 0},
      {"u8 with an offset, anisotropic", {23, 17, 9}, {0.7f, 0.6f, 2.5f}, pack::kElemU8, -40},
      {"u16 HU with an offset", {31, 19, 13}, {0.8f, 0.8f, 1.5f}, pack::kElemU16, -1024},
      {"f32", {19, 23, 7}, {1, 1.5f, 1}, pack::kElemF32, 0},
      {"one voxel deep", {16, 12, 1}, {1, 1, 3}, pack::kElemU8, 0},
  };
  for (const Case& c : cases) {
    float lo = 0, hi = 0;
    const std::vector<std::byte> bytes = field(c, lo, hi);
    const StoredVolume v{c.dims, c.spacing, c.element_type, lo, hi, bytes, c.offset};
    const Gradients want = compute_gradients(normalised_values(v), c.dims, c.spacing);
    const std::vector<uint8_t> have = derived_on_gpu(c, v);
    ASSERT_EQ(have.size(), want.texels.size()) << c.name;
    int worst = 0;
    size_t worst_at = 0, flat = 0;
    for (size_t i = 0; i < have.size(); ++i) {
      const int d = std::abs(int(have[i]) - int(want.texels[i]));
      if (d > worst) worst = d, worst_at = i;
      flat += i % 4 == 3 && want.texels[i] == 0;
    }
    EXPECT_LE(worst, 1) << c.name << ": byte " << worst_at << " is " << int(have[worst_at]) << ", the reference "
                        << int(want.texels[worst_at]) << " (the tolerance validation allows a stored GRAD)";
    EXPECT_GT(flat, 0u) << c.name << ": the field has flat voxels, where the direction is (128, 128, 128)";
  }
}

TEST(GradientPass, DerivedAndStoredGradientsDrawTheSamePictures) {
  for (bool segmented : {true, false}) {
    FixtureOptions stored, derived;
    stored.segmented = derived.segmented = segmented;
    stored.stored_gradients = true;
    stored.spacing = derived.spacing = {1, 1, 2};
    const Fixture a = make_fixture(stored), b = make_fixture(derived);
    const char* what = segmented ? "segmented" : "by value range";
    const Image va = render_pack(a.pack, 64, 64, front_view), vb = render_pack(b.pack, 64, 64, front_view);
    ASSERT_FALSE(va.rgba.empty());
    int worst = 0, lit = 0;
    for (size_t i = 0; i < va.rgba.size(); ++i) {
      worst = std::max(worst, std::abs(int(va.rgba[i]) - int(vb.rgba[i])));
      lit += va.rgba[i] > 20;
    }
    EXPECT_LE(worst, 1) << what << " volume: a derived texel differs from the stored one by at most 1";
    EXPECT_GT(lit, 500) << what;
    auto slice = [](limner_renderer* r) { ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK); };
    const Image sa = render_pack(a.pack, 64, 64, slice), sb = render_pack(b.pack, 64, 64, slice);
    worst = 0;
    for (size_t i = 0; i < sa.rgba.size(); ++i) worst = std::max(worst, std::abs(int(sa.rgba[i]) - int(sb.rgba[i])));
    EXPECT_LE(worst, 1) << what << " slice";
  }
}

// The bench's comparison: gradients at every sample from the volume shade about as the texture
// does (trilinear differences are smoother than differences filtered trilinearly).
TEST(GradientPass, GradientsInTheShaderShadeAlike) {
  const Fixture f = make_fixture();
  limner_renderer_options in_shader{};
  in_shader.flags = LIMNER_RENDERER_SHADER_GRADIENTS;
  const Image a = render_pack(f.pack, 64, 64, front_view), b = render_pack(f.pack, 64, 64, front_view, &in_shader);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  double sum = 0;
  int lit = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
    lit += b.rgba[i] > 20;
  }
  EXPECT_LT(sum / double(a.rgba.size()), 3.0);
  EXPECT_GT(lit, 500);
}

}  // namespace
}  // namespace limner::test
