// Volume renders of the synthetic fixture: object colours, visibility, cutaways, silhouettes,
// determinism, empty-space skipping, and bad packs.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cmath>
#include <cstring>
#include <string>

#include "gl_env.h"
#include "renderer_flags.h"
#include "shader_program.h"

namespace limner::test {
namespace {

constexpr int kSize = 96;

struct Dominance {
  int lit = 0, red = 0, green = 0;
};
// Among pixels brighter than a threshold in columns [x0, x1): how many are red / green dominant.
Dominance dominance(const Image& img, int x0, int x1) {
  Dominance d;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = img.at(x, y);
      if (p[0] + p[1] < 40) continue;
      ++d.lit;
      if (p[0] > p[1])
        ++d.red;
      else if (p[1] > p[0])
        ++d.green;
    }
  return d;
}

bool all_background(const Image& img, int x0, int x1) {
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x)
      if (!img.is_background(x, y)) return false;
  return true;
}

TEST(VolumeRender, EachObjectShowsItsOwnAtlasColours) {
  const Fixture f = make_fixture();
  const Image img = render_pack(f.pack, kSize, kSize, front_view);
  ASSERT_EQ(img.width, kSize);
  const Dominance left = dominance(img, 0, kSize * 2 / 5), right = dominance(img, kSize * 3 / 5, kSize);
  EXPECT_GT(left.lit, 200);
  EXPECT_GT(right.lit, 200);
  EXPECT_GE(left.red, left.lit * 98 / 100) << "red ball shows other colours";
  EXPECT_GE(right.green, right.lit * 98 / 100) << "green ball shows other colours";
}

TEST(VolumeRender, UnsegmentedObjectsColourByValueRange) {
  FixtureOptions o;
  o.segmented = false;
  const Fixture f = make_fixture(o);
  // A slice through both ball centres: value ranges pick each ball's own cube set.
  const Image img = render_pack(
      f.pack, kSize, kSize, [](limner_renderer* r) { ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK); });
  ASSERT_EQ(img.width, kSize);
  // Fixture x = 10 and 22 of 32 map to columns 30 and 66 of 96 (zoom 1 frames the 32 mm extent).
  const uint8_t* red = img.at(30, kSize / 2);
  const uint8_t* green = img.at(66, kSize / 2);
  EXPECT_GT(red[0], red[1] + 30);
  EXPECT_GT(green[1], green[0] + 30);
}

TEST(VolumeRender, HiddenObjectLeavesNoTrace) {
  const Fixture f = make_fixture();
  const Image hidden = render_pack(f.pack, kSize, kSize, [](limner_renderer* r) {
    front_view(r);
    limner_object_params p{};
    ASSERT_EQ(limner_get_object_params(r, 1, &p), LIMNER_OK);
    p.visible = 0;
    ASSERT_EQ(limner_set_object_params(r, 1, &p), LIMNER_OK);
  });
  ASSERT_EQ(hidden.width, kSize);
  EXPECT_TRUE(all_background(hidden, kSize * 3 / 5, kSize));
  const Dominance all = dominance(hidden, 0, kSize);
  EXPECT_GT(all.red, 200);
  EXPECT_EQ(all.green, 0);
  // Same image as making the object fully transparent through its opacity table.
  const Image transparent = render_pack(f.pack, kSize, kSize, [](limner_renderer* r) {
    front_view(r);
    uint32_t n = 0, g = 0, t = 0;
    ASSERT_EQ(limner_get_opacity_table_shape(r, &n, &g, &t), LIMNER_OK);
    std::vector<float> zeros(size_t(n) * g, 0.0f);
    ASSERT_EQ(limner_set_opacity_table(r, 1, zeros.data(), zeros.size()), LIMNER_OK);
  });
  EXPECT_EQ(hidden.rgba, transparent.rgba);
}

TEST(VolumeRender, ClipPlaneRemovesWhatLiesBeyond) {
  const Fixture f = make_fixture();
  const Image img = render_pack(f.pack, kSize, kSize, [](limner_renderer* r) {
    front_view(r);
    const float point[3] = {16, 0, 0}, normal[3] = {1, 0, 0};  // removes x > 16 mm: the green ball
    ASSERT_EQ(limner_set_clip_plane(r, 0, point, normal, 1), LIMNER_OK);
  });
  ASSERT_EQ(img.width, kSize);
  EXPECT_TRUE(all_background(img, kSize / 2 + 2, kSize));
  EXPECT_GT(dominance(img, 0, kSize * 2 / 5).red, 200);
}

TEST(VolumeRender, EllipsoidCutawayRemovesOnlyFlaggedObjects) {
  const Fixture f = make_fixture();
  auto cut = [](bool red_cut) {
    return [red_cut](limner_renderer* r) {
      front_view(r);
      const float c[3] = {10, 16, 16}, radii[3] = {9, 9, 9};
      ASSERT_EQ(limner_set_cutaway_ellipsoid(r, c, radii, 0.1f, 1), LIMNER_OK);
      limner_object_params p{};
      ASSERT_EQ(limner_get_object_params(r, 0, &p), LIMNER_OK);
      p.cutaway = red_cut ? 1 : 0;
      ASSERT_EQ(limner_set_object_params(r, 0, &p), LIMNER_OK);
    };
  };
  const Image cut_red = render_pack(f.pack, kSize, kSize, cut(true));
  const Image kept_red = render_pack(f.pack, kSize, kSize, cut(false));
  EXPECT_LT(dominance(cut_red, 0, kSize * 2 / 5).red, 10);
  EXPECT_GT(dominance(kept_red, 0, kSize * 2 / 5).red, 200);
  EXPECT_GT(dominance(cut_red, kSize * 3 / 5, kSize).green, 200);
}

TEST(VolumeRender, SilhouettesDarkenOutlines) {
  FixtureOptions plain_options, sil_options;
  sil_options.silhouette_strength = 1.0f;  // black silhouettes
  const Image plain = render_pack(make_fixture(plain_options).pack, kSize, kSize, front_view);
  const Image sil = render_pack(make_fixture(sil_options).pack, kSize, kSize, front_view);
  ASSERT_EQ(plain.width, kSize);
  // Outline = lit pixels within 2 pixels of the background; core = lit pixels 6+ pixels inside.
  auto classify = [&](int x, int y, int reach) {
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int xx = std::clamp(x + dx, 0, kSize - 1), yy = std::clamp(y + dy, 0, kSize - 1);
        const uint8_t* p = plain.at(xx, yy);
        if (p[0] + p[1] + p[2] < 30) return true;
      }
    return false;
  };
  double outline_plain = 0, outline_sil = 0, core_plain = 0, core_sil = 0;
  int outline_n = 0, core_n = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const uint8_t* p = plain.at(x, y);
      const uint8_t* s = sil.at(x, y);
      const double bp = p[0] + p[1] + p[2], bs = s[0] + s[1] + s[2];
      if (bp < 30) continue;
      if (classify(x, y, 2))
        outline_plain += bp, outline_sil += bs, ++outline_n;
      else if (!classify(x, y, 6))
        core_plain += bp, core_sil += bs, ++core_n;
    }
  ASSERT_GT(outline_n, 50);
  ASSERT_GT(core_n, 50);
  EXPECT_LT(outline_sil / outline_n, 0.75 * outline_plain / outline_n) << "outlines are not darker";
  EXPECT_LT(outline_sil / outline_plain, core_sil / core_plain) << "outlines darken no more than the core";
}

TEST(VolumeRender, DeterministicAcrossRuns) {
  const Fixture f = make_fixture();
  const Image a = render_pack(f.pack, kSize, kSize, front_view);
  const Image b = render_pack(f.pack, kSize, kSize, front_view);
  ASSERT_FALSE(a.rgba.empty());
  EXPECT_EQ(a.rgba, b.rgba);
}

// The same values stored with an offset (SVOL params[0], feature bit 5) draw the same pictures,
// byte for byte: the offset enters the texel-to-value map, nothing else. Unsegmented, so that the
// value -> object table and the brick ranges depend on the values too.
TEST(VolumeRender, ValueOffsetDrawsTheSamePictures) {
  for (bool segmented : {true, false}) {
    FixtureOptions plain, shifted;
    plain.segmented = shifted.segmented = segmented;
    shifted.value_offset = 10;  // stored 0..190 for the values 10..200
    const Fixture a = make_fixture(plain), b = make_fixture(shifted);
    const Image va = render_pack(a.pack, kSize, kSize, front_view), vb = render_pack(b.pack, kSize, kSize, front_view);
    ASSERT_FALSE(va.rgba.empty());
    EXPECT_EQ(va.rgba, vb.rgba) << (segmented ? "segmented" : "by value range") << " volume";
    auto slice = [](limner_renderer* r) { ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK); };
    EXPECT_EQ(render_pack(a.pack, kSize, kSize, slice).rgba, render_pack(b.pack, kSize, kSize, slice).rgba)
        << (segmented ? "segmented" : "by value range") << " slice";
  }
}

TEST(VolumeRender, EmptySpaceSkippingTakesTheSameSamples) {
  const Fixture f = make_fixture();
  auto oblique = [](limner_renderer* r) { ASSERT_EQ(limner_set_orbit(r, -50, 30, 1), LIMNER_OK); };
  limner_renderer_options fixed{};
  fixed.flags = LIMNER_RENDERER_FIXED_STEP;  // the adaptive step has its own test below
  const Image skipped = render_pack(f.pack, kSize, kSize, oblique, &fixed);
  limner_renderer_options full{};
  full.flags = LIMNER_RENDERER_NO_EMPTY_SPACE_SKIPPING | LIMNER_RENDERER_FIXED_STEP;
  const Image marched = render_pack(f.pack, kSize, kSize, oblique, &full);
  ASSERT_EQ(skipped.rgba.size(), marched.rgba.size());
  int differing = 0, lit = 0;
  for (size_t i = 0; i < skipped.rgba.size(); ++i) {
    if (std::abs(int(skipped.rgba[i]) - int(marched.rgba[i])) > 2) ++differing;
    lit += marched.rgba[i] > 20;
  }
  EXPECT_GT(lit, 500);
  EXPECT_LE(differing, int(skipped.rgba.size() / 1000));
}

// Longer steps through samples below every shown object's opacity go back to the fine grid on a
// sample that may contribute, so they change the image only where a feature thinner than the
// long step lies between two empty samples. Tolerance: mean absolute difference <= 0.5 / 255 per
// channel and at most 1 channel in 500 more than 8 / 255 apart. Against the fixed step with
// skipping off (every sample taken), at the fixture's sharp-edged spheres seen obliquely.
TEST(VolumeRender, AdaptiveStepMatchesTheFixedStep) {
  const Fixture f = make_fixture();
  auto oblique = [](limner_renderer* r) { ASSERT_EQ(limner_set_orbit(r, -50, 30, 1), LIMNER_OK); };
  const Image adaptive = render_pack(f.pack, kSize, kSize, oblique);
  limner_renderer_options fixed{};
  fixed.flags = LIMNER_RENDERER_FIXED_STEP;
  const Image reference = render_pack(f.pack, kSize, kSize, oblique, &fixed);
  ASSERT_EQ(adaptive.rgba.size(), reference.rgba.size());
  double sum = 0;
  int far = 0, lit = 0, channels = 0;
  for (size_t i = 0; i < adaptive.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const int d = std::abs(int(adaptive.rgba[i]) - int(reference.rgba[i]));
    sum += d;
    far += d > 8;
    lit += reference.rgba[i] > 20;
    ++channels;
  }
  EXPECT_GT(lit, 500);
  EXPECT_LE(sum / channels, 0.5);
  EXPECT_LE(far, channels / 500);
}

TEST(VolumeRender, TwoDimensionalOpacityTables) {
  FixtureOptions o;
  o.rank3_tf = 8;
  const Image img = render_pack(make_fixture(o).pack, kSize, kSize, front_view);
  EXPECT_GT(dominance(img, 0, kSize * 2 / 5).red, 200);
  EXPECT_GT(dominance(img, kSize * 3 / 5, kSize).green, 200);
}

TEST(Renderer, MemoryReportCountsSections) {
  const Fixture f = make_fixture();
  gl_context(8, 8);
  limner_pack* p = nullptr;
  ASSERT_EQ(limner_pack_open_memory(f.pack.data(), f.pack.size(), &p), LIMNER_OK);
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(p, nullptr, &r), LIMNER_OK) << limner_last_error();
  limner_memory_report m{};
  ASSERT_EQ(limner_renderer_memory(r, &m), LIMNER_OK);
  EXPECT_EQ(m.volume, 32u * 32 * 32);
  EXPECT_EQ(m.gradients, 0u) << "the fixture derives its gradients at the first volume frame";
  EXPECT_EQ(m.labels, 32u * 32 * 32);
  EXPECT_EQ(m.tiling, 8u * 8 * 8);
  EXPECT_EQ(m.atlas, 16u * 16 * 8 * 4);
  EXPECT_EQ(m.textured_sets, 2u);
  EXPECT_EQ(m.full_textures, 2u * 32 * 32 * 32 * 4);
  EXPECT_EQ(m.total, m.volume + m.gradients + m.labels + m.tiling + m.atlas + m.objects + m.opacity + m.bricks);
  ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
  ASSERT_EQ(limner_render(r, 8, 8), LIMNER_OK);
  ASSERT_EQ(limner_renderer_memory(r, &m), LIMNER_OK);
  EXPECT_EQ(m.gradients, 0u) << "a slice computes its gradients";
  ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_VOLUME), LIMNER_OK);
  ASSERT_EQ(limner_render(r, 8, 8), LIMNER_OK);
  ASSERT_EQ(limner_renderer_memory(r, &m), LIMNER_OK);
  EXPECT_EQ(m.gradients, 32u * 32 * 32 * 4);
  EXPECT_EQ(m.total, m.volume + m.gradients + m.labels + m.tiling + m.atlas + m.objects + m.opacity + m.bricks);
  EXPECT_EQ(limner_pack_find_object(p, "green"), 1);
  EXPECT_EQ(limner_pack_find_object(p, "blue"), -1);
  limner_renderer_destroy(r);
  limner_pack_close(p);
}

TEST(Renderer, RefusesWithoutACurrentContext) {
  const Fixture f = make_fixture();
  gl_context(8, 8);
  EGLDisplay display = eglGetCurrentDisplay();
  EGLContext context = eglGetCurrentContext();
  ASSERT_NE(context, EGL_NO_CONTEXT);
  ASSERT_TRUE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT));
  limner_pack* p = nullptr;
  ASSERT_EQ(limner_pack_open_memory(f.pack.data(), f.pack.size(), &p), LIMNER_OK);
  limner_renderer* r = nullptr;
  EXPECT_EQ(limner_renderer_create(p, nullptr, &r), LIMNER_ERROR_GL);
  EXPECT_EQ(r, nullptr);
  EXPECT_NE(std::string(limner_last_error()).find("no current OpenGL context"), std::string::npos);
  limner_pack_close(p);
  ASSERT_TRUE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context));
}

TEST(Renderer, ShaderCompileErrorsCarryTheGlslLog) {
  gl_context(8, 8);
  const std::string prelude = rt::glsl_prelude(rt::GlslDialect::core330);
  auto result = rt::Program::build(prelude + "out vec2 v; void main() { gl_Position = vec4(0.0); v = vec2(1.0); }",
                                   prelude + "out vec4 c; void main() { c = undefined_thing; }", "broken.glsl");
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, Errc::gl_error);
  EXPECT_NE(result.error().message.find("broken.glsl"), std::string::npos);
  EXPECT_NE(result.error().message.find("undefined_thing"), std::string::npos) << result.error().message;
}

TEST(Renderer, RejectsBadArguments) {
  const Fixture f = make_fixture();
  gl_context(8, 8);
  limner_pack* p = nullptr;
  ASSERT_EQ(limner_pack_open_memory(f.pack.data(), f.pack.size(), &p), LIMNER_OK);
  limner_renderer* r = nullptr;
  ASSERT_EQ(limner_renderer_create(p, nullptr, &r), LIMNER_OK);
  EXPECT_EQ(limner_render(r, 0, 10), LIMNER_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(limner_set_sample_distance(r, std::nanf("")), LIMNER_ERROR_INVALID_ARGUMENT);
  limner_object_params params{};
  EXPECT_EQ(limner_get_object_params(r, 7, &params), LIMNER_ERROR_NOT_FOUND);
  const float zero[3] = {0, 0, 0};
  EXPECT_EQ(limner_set_plane(r, zero, zero), LIMNER_ERROR_INVALID_ARGUMENT);
  EXPECT_GT(std::strlen(limner_last_error()), 0u);
  EXPECT_EQ(limner_render(nullptr, 8, 8), LIMNER_ERROR_INVALID_ARGUMENT);
  limner_renderer_destroy(r);
  limner_pack_close(p);
}

// Truncated and corrupted copies: an error with a message from open or create, never a crash.
TEST(BadPacks, TruncatedAndCorruptedCopiesFailCleanly) {
  const Fixture f = make_fixture();
  gl_context(8, 8);
  auto try_load = [](const std::vector<std::byte>& bytes, std::string& message) {
    limner_pack* p = nullptr;
    limner_status st = limner_pack_open_memory(bytes.data(), bytes.size(), &p);
    if (st == LIMNER_OK) {
      limner_renderer* r = nullptr;
      st = limner_renderer_create(p, nullptr, &r);
      if (st == LIMNER_OK) st = limner_render(r, 8, 8);
      limner_renderer_destroy(r);
      limner_pack_close(p);
    }
    message = st == LIMNER_OK ? "" : limner_last_error();
    return st;
  };
  std::string message;
  for (size_t cut :
       {size_t(0), size_t(7), size_t(64), size_t(128), f.pack.size() / 3, f.pack.size() / 2, f.pack.size() - 1}) {
    // Cut 0 is one zero byte (an empty buffer is refused before it is read).
    std::vector<std::byte> truncated(f.pack.begin(), f.pack.begin() + std::ptrdiff_t(std::max<size_t>(cut, 1)));
    if (cut == 0) truncated[0] = std::byte{0};
    EXPECT_NE(try_load(truncated, message), LIMNER_OK) << "truncated at " << cut;
    EXPECT_FALSE(message.empty());
  }
  // Flip one byte inside every section payload and in the header/table: checksums catch them.
  limner_pack* p = nullptr;
  ASSERT_EQ(limner_pack_open_memory(f.pack.data(), f.pack.size(), &p), LIMNER_OK);
  limner_pack_close(p);
  int failures = 0, trials = 0;
  for (size_t offset = 0; offset < f.pack.size(); offset += 997) {
    std::vector<std::byte> corrupt = f.pack;
    corrupt[offset] ^= std::byte{0x5A};
    ++trials;
    if (try_load(corrupt, message) != LIMNER_OK) {
      ++failures;
      EXPECT_FALSE(message.empty());
    }
  }
  // Only alignment padding between sections is unprotected by checksums.
  EXPECT_GE(failures, trials * 9 / 10);
}

// The shaders also compile as GLSL ES 3.00 (for a WebGL2 player) under an ES 3.0 context.
TEST(Shaders, CompileAsGlslEs300) {
  gl_context(8, 8);
  EGLDisplay display = eglGetCurrentDisplay();
  EGLContext desktop = eglGetCurrentContext();
  ASSERT_TRUE(eglBindAPI(EGL_OPENGL_ES_API));
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  EGLContext es = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  eglBindAPI(EGL_OPENGL_API);
  if (es == EGL_NO_CONTEXT) GTEST_SKIP() << "no GLES 3.0 context on this EGL";
  ASSERT_TRUE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, es));
  // The shipped variant (every speed-up on, the shader's defaults) and the comparison one (all off,
  // gradients in the shader); the load-time gradient pass.
  const std::string speedups_off =
      "#define LIMNER_ADAPTIVE_STEP 0\n#define LIMNER_JITTER 0\n#define LIMNER_CUBE_CACHE 0\n"
      "#define LIMNER_REFINE_ENTRY 0\n#define LIMNER_SHADER_GRADIENTS 1\n";
  for (const std::string& defines : {std::string(), speedups_off})
    for (const char* stage : {"gradient.frag", "slice.frag", "volume.frag"}) {
      auto program = rt::Program::build(rt::shader_source(rt::GlslDialect::es300, "fullscreen.vert"),
                                        rt::shader_source(rt::GlslDialect::es300, stage, defines), stage);
      EXPECT_TRUE(program.ok()) << (program.ok() ? "" : program.error().message);
    }
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, desktop);
  eglDestroyContext(display, es);
}

}  // namespace
}  // namespace limner::test
