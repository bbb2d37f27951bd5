// One headless context per test process (EGL surfaceless; llvmpipe here), and small helpers.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "fixture.h"
#include "limner/limner.h"

namespace limner::test {

inline limner_headless* gl_context(int width, int height) {
  static limner_headless* headless = [] {
    limner_headless* h = nullptr;
    if (limner_headless_create(8, 8, &h) != LIMNER_OK) {
      ADD_FAILURE() << "no headless GL context: " << limner_last_error();
      return static_cast<limner_headless*>(nullptr);
    }
    return h;
  }();
  if (headless) {
    EXPECT_EQ(limner_headless_resize(headless, width, height), LIMNER_OK) << limner_last_error();
  }
  return headless;
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
  bool is_background(int x, int y) const {  // opaque black
    const uint8_t* p = at(x, y);
    return p[0] == 0 && p[1] == 0 && p[2] == 0;
  }
};

// Opens `pack`, creates a renderer, lets `setup` configure it, renders one frame, reads it back.
inline Image render_pack(const std::vector<std::byte>& pack, int width, int height,
                         const std::function<void(limner_renderer*)>& setup,
                         const limner_renderer_options* options = nullptr) {
  Image img;
  limner_headless* h = gl_context(width, height);
  if (!h) return img;
  limner_pack* p = nullptr;
  EXPECT_EQ(limner_pack_open_memory(pack.data(), pack.size(), &p), LIMNER_OK) << limner_last_error();
  if (!p) return img;
  limner_renderer* r = nullptr;
  EXPECT_EQ(limner_renderer_create(p, options, &r), LIMNER_OK) << limner_last_error();
  limner_pack_close(p);  // the renderer does not need the pack after creation
  if (!r) return img;
  if (setup) setup(r);
  EXPECT_EQ(limner_render(r, width, height), LIMNER_OK) << limner_last_error();
  img.width = width;
  img.height = height;
  img.rgba.resize(size_t(width) * height * 4);
  EXPECT_EQ(limner_headless_read_rgba(h, img.rgba.data()), LIMNER_OK);
  limner_renderer_destroy(r);
  return img;
}

// Front view: looking along +y at the centre of the 32^3 fixture, z up; red ball left, green right.
inline void front_view(limner_renderer* r) {
  limner_camera cam{{16, -90, 16}, {16, 16, 16}, {0, 0, 1}, 30};
  ASSERT_EQ(limner_set_camera(r, &cam), LIMNER_OK);
  ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_VOLUME), LIMNER_OK);
}

}  // namespace limner::test
