// image_diff: how far apart two renders are. Prints, over the RGB channels of every pixel:
//   mad=M (mean absolute difference in 1/255 units)  max=X  over8=F (fraction of pixels with a
//   channel more than 8/255 apart). Exits 1 when M exceeds --max-mad (default: never).
//
//   image_diff A.png B.png [--max-mad M]
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Image {
  png_uint_32 width = 0, height = 0;
  std::vector<png_byte> rgba;
};

bool read_png(const char* path, Image& out) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path)) {
    std::fprintf(stderr, "image_diff: %s: %s\n", path, img.message);
    return false;
  }
  img.format = PNG_FORMAT_RGBA;
  out.width = img.width;
  out.height = img.height;
  out.rgba.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    std::fprintf(stderr, "image_diff: %s: %s\n", path, img.message);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 5 && std::strcmp(argv[3], "--max-mad") == 0)) {
    std::fprintf(stderr, "usage: image_diff A.png B.png [--max-mad M]\n");
    return 2;
  }
  Image a, b;
  if (!read_png(argv[1], a) || !read_png(argv[2], b)) return 2;
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "image_diff: sizes differ: %ux%u vs %ux%u\n", a.width, a.height, b.width, b.height);
    return 2;
  }
  const size_t pixels = size_t(a.width) * a.height;
  double sum = 0;
  int max_diff = 0;
  size_t over8 = 0;
  for (size_t i = 0; i < pixels; ++i) {
    int pixel_max = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c]));
      sum += d;
      pixel_max = std::max(pixel_max, d);
    }
    max_diff = std::max(max_diff, pixel_max);
    if (pixel_max > 8) ++over8;
  }
  const double mad = sum / (3.0 * double(pixels));
  std::printf("mad=%.3f max=%d over8=%.4f\n", mad, max_diff, double(over8) / double(pixels));
  return argc == 5 && mad > std::atof(argv[4]) ? 1 : 0;
}
