// PNG output through libpng, written to a temporary file beside the target and renamed.
#include <png.h>

#include <unistd.h>
#include <cstdio>
#include <string>

#include "c_api_internal.h"

namespace {

// libpng reports errors by longjmp; nothing here is changed between setjmp and the jump.
bool encode(FILE* f, int width, int height, const uint8_t* rgba) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, rgba + size_t(y) * size_t(width) * 4);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

extern "C" limner_status limner_write_png(const char* path, int width, int height, const uint8_t* rgba) {
  using limner::capi::fail;
  if (!path || !rgba || width <= 0 || height <= 0)
    return fail(LIMNER_ERROR_INVALID_ARGUMENT, "limner_write_png: bad arguments");
  const std::string target = path;
  const std::string temp = target + ".tmp" + std::to_string(::getpid());
  FILE* f = std::fopen(temp.c_str(), "wb");
  if (!f) return fail(LIMNER_ERROR_IO, "cannot create " + temp);
  bool ok = encode(f, width, height, rgba);
  if (std::fclose(f) != 0) ok = false;
  if (!ok || std::rename(temp.c_str(), target.c_str()) != 0) {
    std::remove(temp.c_str());
    return fail(LIMNER_ERROR_IO, "cannot write " + target);
  }
  return LIMNER_OK;
}
