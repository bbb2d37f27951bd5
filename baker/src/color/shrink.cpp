// Example shrinking by pixel subsampling: one pixel (and its mask value) per f x f block.
// A box filter averages each block, which keeps the mean but removes the fine texture's
// variance, so every cluster sigma that Eq. 3 copies came out too small. A subsample keeps
// each pixel's own colour, hence the colour distribution (means, sigmas, cluster areas) up to
// sampling error. The pixel is drawn at a fixed pseudo-random place in its block: a fixed place
// (the centre) aliases with regular patterns (brick courses, mortar) and biases the statistics.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "limner/color_transfer.h"

namespace limner {
namespace {

uint64_t mix(uint64_t z) {  // splitmix64: a fixed, well spread place per block
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

int example_shrink_factor(int width, int height, int max_pixels) {
  const double pixels = static_cast<double>(width) * static_cast<double>(height);
  if (max_pixels < 1 || pixels <= max_pixels) return 1;
  // The image keeps (width / f) x (height / f) pixels, rounded down, so f can be below
  // sqrt(pixels / max_pixels): start there and take the first that fits.
  int f = std::max(1, static_cast<int>(std::sqrt(pixels / max_pixels)));
  while (static_cast<double>(width / f) * static_cast<double>(height / f) > max_pixels) ++f;
  return f;
}

Image shrink_example(Image image, int max_pixels) {
  const int f = example_shrink_factor(image.width, image.height, max_pixels);
  if (f <= 1 || image.width / f < 1 || image.height / f < 1) return image;
  Image out;
  out.width = image.width / f, out.height = image.height / f;
  out.rgb.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 3);
  if (!image.mask.empty()) out.mask.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height));
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const uint64_t h = mix(static_cast<uint64_t>(y) * static_cast<uint64_t>(out.width) + static_cast<uint64_t>(x));
      const int dx = static_cast<int>(h % static_cast<uint64_t>(f)),
                dy = static_cast<int>((h >> 32) % static_cast<uint64_t>(f));
      const size_t from =
          static_cast<size_t>(y * f + dy) * static_cast<size_t>(image.width) + static_cast<size_t>(x * f + dx);
      const size_t to = static_cast<size_t>(y) * static_cast<size_t>(out.width) + static_cast<size_t>(x);
      for (size_t c = 0; c < 3; ++c) out.rgb[to * 3 + c] = image.rgb[from * 3 + c];
      if (!image.mask.empty()) out.mask[to] = image.mask[from];
    }
  return out;
}

}  // namespace limner
