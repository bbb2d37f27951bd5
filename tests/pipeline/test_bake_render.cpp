// The whole loop in one test process: a tiny synthetic recipe baked by the library, the pack
// rendered through the runtime's C API (headless EGL, llvmpipe), the pixels checked against
// where the recipe put each object.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>

#include "limner/limner.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "limner/volume.h"
#include "renderer_flags.h"

namespace limner {
namespace {

namespace fs = std::filesystem;

constexpr int kN = 32;     // volume edge, voxels of 1 mm
constexpr int kSize = 96;  // image edge: the slice view frames the 32 mm extent at 3 px per mm
constexpr float kRadius = 6.0f;
// Object a: a ball left of the centre; object b: one right of it (x = 10 and 22).
int label_at(int x, int y, int z) {
  for (int l = 1; l <= 2; ++l) {
    const float cx = l == 1 ? 10.0f : 22.0f, dx = float(x) - cx, dy = float(y) - 16, dz = float(z) - 16;
    if (dx * dx + dy * dy + dz * dz <= kRadius * kRadius) return l;
  }
  return 0;
}

struct Image {
  std::vector<uint8_t> rgba;
  const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * kSize + x) * 4]; }
  bool background(int x, int y) const { return at(x, y)[0] == 0 && at(x, y)[1] == 0 && at(x, y)[2] == 0; }
};

class BakeRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("limner_bake_render_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    Volume v;
    v.grid.dims = {kN, kN, kN};
    LabelVolume l;
    l.grid = v.grid;
    for (int z = 0; z < kN; ++z)
      for (int y = 0; y < kN; ++y)
        for (int x = 0; x < kN; ++x) {
          const int label = label_at(x, y, z);
          l.labels.push_back(label);
          v.data.push_back(float((label == 1 ? 90 : label == 2 ? 200 : 20) + (x * 7 + y * 3 + z * 5) % 23));
        }
    ASSERT_TRUE(write_nifti((dir_ / "v.nii.gz").string(), v).ok());
    ASSERT_TRUE(write_nifti_labels((dir_ / "l.nii.gz").string(), l).ok());
    auto recipe = parse_recipe(R"({"volume": "v.nii.gz", "labels": "l.nii.gz", "settings": {"seed": 3},
      "objects": [{"name": "a", "label": 1, "cube_size": 4, "render_scale": 4},
                  {"name": "b", "label": 2, "cube_size": 4, "render_scale": 4}]})",
                               dir_.string());
    ASSERT_TRUE(recipe.ok()) << recipe.error().message;
    BakeOptions options;
    options.out = (dir_ / "p.limner").string();
    options.quiet = true;
    auto report = bake(*recipe, options);
    ASSERT_TRUE(report.ok()) << report.error().message;
    ASSERT_EQ(limner_headless_create(kSize, kSize, &headless_), LIMNER_OK) << limner_last_error();
  }
  static void TearDownTestSuite() {
    limner_headless_destroy(headless_);
    fs::remove_all(dir_);
  }

  // One frame of the baked pack after `setup`.
  static Image render(const std::function<void(limner_renderer*)>& setup, uint32_t flags = 0) {
    Image img;
    limner_pack* pack = nullptr;
    EXPECT_EQ(limner_pack_open((dir_ / "p.limner").string().c_str(), &pack), LIMNER_OK) << limner_last_error();
    if (!pack) return img;
    EXPECT_EQ(limner_pack_object_count(pack), 2u);
    limner_renderer_options options{};
    options.flags = flags;
    limner_renderer* r = nullptr;
    EXPECT_EQ(limner_renderer_create(pack, &options, &r), LIMNER_OK) << limner_last_error();
    limner_pack_close(pack);
    if (!r) return img;
    setup(r);
    EXPECT_EQ(limner_render(r, kSize, kSize), LIMNER_OK) << limner_last_error();
    img.rgba.resize(size_t(kSize) * kSize * 4);
    EXPECT_EQ(limner_headless_read_rgba(headless_, img.rgba.data()), LIMNER_OK);
    limner_renderer_destroy(r);
    // To look at a frame: LIMNER_TEST_IMAGES=folder writes each one there as a PNG.
    if (const char* out = std::getenv("LIMNER_TEST_IMAGES")) {
      static int frame = 0;
      const std::string png = std::string(out) + "/bake_render_" + std::to_string(frame++) + ".png";
      EXPECT_EQ(limner_write_png(png.c_str(), kSize, kSize, img.rgba.data()), LIMNER_OK);
    }
    return img;
  }
  static void front_view(limner_renderer* r) {  // looking along +y, z up: a left, b right
    limner_camera cam{{16, -90, 16}, {16, 16, 16}, {0, 0, 1}, 30};
    ASSERT_EQ(limner_set_camera(r, &cam), LIMNER_OK);
    ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_VOLUME), LIMNER_OK);
  }
  static void hide(limner_renderer* r, uint32_t object) {
    limner_object_params p{};
    ASSERT_EQ(limner_get_object_params(r, object, &p), LIMNER_OK);
    p.visible = 0;
    ASSERT_EQ(limner_set_object_params(r, object, &p), LIMNER_OK);
  }

  static fs::path dir_;
  static limner_headless* headless_;
};
fs::path BakeRender::dir_;
limner_headless* BakeRender::headless_ = nullptr;

// The slice through the ball centres, objects as ids: each pixel shows the object whose label the
// recipe gave its voxel (the balls' areas within the anti-aliasing of their rims).
TEST_F(BakeRender, SliceShowsEachObjectWhereTheRecipePutIt) {
  const Image img = render(
      [](limner_renderer* r) {
        ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
        ASSERT_EQ(limner_set_plane_axis(r, 2, 16.5f / kN), LIMNER_OK);  // through voxel centres z = 16
      },
      LIMNER_RENDERER_OBJECT_IDS);
  ASSERT_EQ(img.rgba.size(), size_t(kSize) * kSize * 4);
  EXPECT_EQ(img.at(31, kSize / 2)[0], 1);  // voxel x = 10 (10.5 mm): object a
  EXPECT_EQ(img.at(67, kSize / 2)[0], 2);  // voxel x = 22: object b
  EXPECT_EQ(img.at(3, 3)[0], 0);           // a corner: no object
  int area[3] = {0, 0, 0};
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const int id = img.at(x, y)[0];
      ASSERT_LE(id, 2) << "pixel " << x << "," << y;
      ++area[id];
    }
  const double disc = M_PI * kRadius * kRadius * 9;  // 3 px per mm
  EXPECT_NEAR(area[1], disc, 0.25 * disc);
  EXPECT_NEAR(area[2], disc, 0.25 * disc);
}

// The volume view shows both objects; hiding b leaves its side empty and a's side as it was.
TEST_F(BakeRender, VolumeShowsBothObjectsAndHidingOneRemovesIt) {
  const Image both = render(front_view);
  const Image without_b = render([](limner_renderer* r) {
    front_view(r);
    hide(r, 1);
  });
  ASSERT_EQ(both.rgba.size(), without_b.rgba.size());
  ASSERT_FALSE(both.rgba.empty());
  int left = 0, right = 0, right_after = 0, left_changed = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (x < 40) left += !both.background(x, y);
      if (x >= 56) right += !both.background(x, y), right_after += !without_b.background(x, y);
      if (x < 40) left_changed += std::memcmp(both.at(x, y), without_b.at(x, y), 4) != 0;
    }
  EXPECT_GT(left, 100) << "object a is not drawn";
  EXPECT_GT(right, 100) << "object b is not drawn";
  EXPECT_EQ(right_after, 0) << "hidden object b still drawn";
  EXPECT_EQ(left_changed, 0) << "hiding b changed object a";
}

}  // namespace
}  // namespace limner
