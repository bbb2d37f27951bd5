// looks_like_bench: how much each object's rendered texture looks like its example image.
// The measure (measure.cpp) mirrors ../shared/tools/looks_like (looks_like(), palette_fit(),
// object_region()) with the same constants; the renders (planes.cpp) go through the runtime's C
// API. The definition: docs/cubes.md, "Looks like its example".
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "limner/limner.h"

namespace looks_like {

// ---- The measure (measure.cpp) ----

// 8-bit RGB, rows from the top: what PIL holds (the example is resized as PIL resizes it).
struct Image8 {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;  // w * h * 3
};

// One rendered plane of an object: its pixels (RGB in [0,1]) and where the object is.
struct Region {
  int w = 0, h = 0;
  std::vector<float> rgb;     // w * h * 3
  std::vector<uint8_t> mask;  // w * h, 1 = the object
};

struct Figure {
  bool measured = false;               // false: at no scale did all three octaves have enough patches
  double looks_like = 0;               // mean of per_octave at the best scale
  double scale = 0;                    // example scale against the render: 0.25, 0.5, 1 or 2
  std::array<double, 3> per_octave{};  // full, 1/2, 1/4: distance over the flat fill's
  std::array<double, 3> d{};           // the distances themselves (CIELab / 100)
};

struct PaletteFit {
  double fit = 0;  // share of sampled object pixels within delta_e of an example colour
  int pixels = 0;  // pixels sampled
};

inline constexpr int kPatch = 5;          // patch edge in pixels
inline constexpr int kMaxPatches = 3000;  // per side, drawn at random
inline constexpr int kMinObjectPatches = 100;
inline constexpr double kPaletteDeltaE = 10.0;
inline constexpr int kPalettePixels = 20000;

// Bidirectional nearest-patch distance at three octaves over four example scales.
Figure measure(const Image8& example, const std::vector<Region>& regions, uint64_t seed = 0);
PaletteFit palette_fit(const Image8& example, const std::vector<Region>& regions, uint64_t seed = 0);

// object_region() of the Python: where ON and OFF differ (sum of |RGB| > 0.02), closed 4 times,
// holes filled, opened 2 times (4-connected cross, outside the image counts as empty).
std::vector<uint8_t> diff_region(const std::vector<uint8_t>& on_rgba, const std::vector<uint8_t>& off_rgba, int w,
                                 int h);

// PIL's Image.resize of an 8-bit image (BOX when shrinking, BILINEAR otherwise, as looks_like does).
Image8 pil_resize(const Image8& in, int w, int h, bool box);

// ---- The renders (planes.cpp) ----

inline constexpr int kPixelsPerVoxel = 8;
inline constexpr int kMaxPlanePixels = 1024;  // per image side

struct PlaneRender {
  std::string name;  // sagittal, coronal, axial, oblique
  int w = 0, h = 0;
  std::vector<uint8_t> on, off, ids;  // RGBA8, first row on top; off only when asked for
};

struct ObjectRenders {
  std::array<double, 3> centre{};  // world mm: the voxel centroid (LABL), else the volume centre
  bool centre_from_labels = false;
  std::vector<PlaneRender> planes;  // the planes that cut the object
};

// A pack on a headless context, with one colour and one object-id renderer.
class Renders {
 public:
  Renders() = default;
  Renders(const Renders&) = delete;
  Renders& operator=(const Renders&) = delete;
  ~Renders();
  // "" on success, else a one-line message naming the file; status() says what failed.
  std::string open(const std::string& pack_path);
  limner_status status() const { return status_; }
  limner_pack* pack() const { return pack_; }
  const char* device() const { return headless_ ? limner_headless_description(headless_) : ""; }
  // The four planes of object `index` (OBJS order); `with_off` also renders it hidden.
  std::string render(uint32_t index, bool with_off, ObjectRenders& out);

 private:
  std::string render_plane(uint32_t index, const std::array<double, 3>& point, const std::array<double, 3>& normal,
                           bool with_off, PlaneRender& out, bool& empty);
  std::string draw(limner_renderer* r, int w, int h, std::vector<uint8_t>& rgba);
  std::string failed(limner_status status, const char* what);

  std::string path_;
  limner_status status_ = LIMNER_OK;
  limner_pack* pack_ = nullptr;
  limner_headless* headless_ = nullptr;
  limner_renderer* colour_ = nullptr;
  limner_renderer* ids_ = nullptr;
  limner_volume_info info_{};
  std::vector<std::array<double, 4>> centroids_;  // per object: sum of voxel indices, count
};

}  // namespace looks_like
