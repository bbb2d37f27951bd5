// Images through OpenImageIO (PNG, JPEG, TIFF, EXR, ...): the only file that includes it.
// Pixel values are used as stored (no sRGB linearisation), read as float and clamped to [0,1].
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include "io/io_internal.h"

namespace limner {
namespace io {
namespace {

struct Decoded {
  int width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<float> alpha;  // empty when the image has none
};

Result<Decoded> decode(const std::string& path) {
  if (Status s = check_readable(path); !s.ok()) return s.error();
  // OpenImageIO decodes a cut JPEG as grey below the cut without an error.
  if (Status s = check_image_holds(path); !s.ok()) return s.error();
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
      std::string why = OIIO::geterror();
      if (why.empty()) why = "unreadable image";
      const size_t nl = why.find('\n');
      if (nl != std::string::npos) why = why.substr(0, nl);
      return file_error(path, "cannot read image: " + why);
    }
    const OIIO::ImageSpec& spec = in->spec();
    const int nch = spec.nchannels;
    if (spec.width <= 0 || spec.height <= 0 || nch <= 0) return file_error(path, "image has no pixels");
    if (spec.depth > 1) return file_error(path, "3D images are not supported as examples");
    if (static_cast<int64_t>(spec.width) * spec.height > (int64_t(1) << 31)) return file_error(path, "image too large");
    std::vector<float> pixels(static_cast<size_t>(spec.width) * spec.height * nch);
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, pixels.data())) {
      std::string why = in->geterror();
      const size_t nl = why.find('\n');
      if (nl != std::string::npos) why = why.substr(0, nl);
      return file_error(path, "cannot decode image: " + why);
    }
    in->close();
    int alpha = spec.alpha_channel;
    if (alpha < 0 && (nch == 2 || nch == 4)) alpha = nch - 1;
    Decoded d;
    d.width = spec.width;
    d.height = spec.height;
    const size_t n = static_cast<size_t>(d.width) * d.height;
    d.rgb.resize(n * 3);
    if (alpha >= 0) d.alpha.resize(n);
    const bool grey = nch < 3 || (nch == 3 && alpha >= 0) || (nch == 4 && alpha >= 0 && alpha < 3);
    auto clamp01 = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : v; };
    for (size_t i = 0; i < n; ++i) {
      const float* p = &pixels[i * nch];
      for (int c = 0; c < 3; ++c) d.rgb[i * 3 + c] = clamp01(grey ? p[0] : p[c]);
      if (alpha >= 0) d.alpha[i] = p[alpha];
    }
    return d;
  } catch (const std::exception& e) {
    return file_error(path, std::string("OpenImageIO: ") + e.what());
  }
}

}  // namespace
}  // namespace io

Result<Image> read_image(const std::string& path, bool alpha_as_mask) {
  auto d = io::decode(path);
  if (!d) return std::move(d).error();
  Image image;
  image.width = d->width;
  image.height = d->height;
  image.rgb = std::move(d->rgb);
  if (alpha_as_mask) {
    if (d->alpha.empty()) return io::file_error(path, "has no alpha channel to use as the example mask");
    image.mask.resize(d->alpha.size());
    for (size_t i = 0; i < d->alpha.size(); ++i) image.mask[i] = d->alpha[i] > 0.5f ? 1 : 0;
  }
  return image;
}

Result<std::vector<uint8_t>> read_mask_image(const std::string& path, int width, int height) {
  auto d = io::decode(path);
  if (!d) return std::move(d).error();
  if (d->width != width || d->height != height)
    return io::file_error(path, "mask is " + std::to_string(d->width) + "x" + std::to_string(d->height) +
                                    " but the example is " + std::to_string(width) + "x" + std::to_string(height));
  // Inside where the brightest colour channel is above half (and, with alpha, where opaque).
  std::vector<uint8_t> mask(static_cast<size_t>(width) * height);
  for (size_t i = 0; i < mask.size(); ++i) {
    const float v = std::max({d->rgb[i * 3], d->rgb[i * 3 + 1], d->rgb[i * 3 + 2]});
    const bool opaque = d->alpha.empty() || d->alpha[i] > 0.5f;
    mask[i] = (v > 0.5f && opaque) ? 1 : 0;
  }
  return mask;
}

}  // namespace limner
