// The renders of looks_like_bench: four slices through an object's centre (three orthogonal
// planes and one oblique), each at 8 px per voxel, cropped to the object's extent on that plane
// (at most 1024 px a side), with the object shown, with it hidden, and as object ids.
//
// The crop: a coarse object-id render of the whole plane (zoom framing the volume's diagonal)
// gives the object's extent along the plane's image axes; the fine render pans to it. The image
// axes are the renderer's (renderer.cpp, slice mode): u = normalize(cross(hint, n)), v = n x u,
// hint = +y when |n.z| > 0.9 else +z, centred on the volume centre projected onto the plane.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "looks_like.h"
#include "renderer_flags.h"

namespace looks_like {
namespace {

constexpr int kCoarse = 512;  // pixels a side of the coarse id render

using V3 = std::array<double, 3>;
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 normalize(const V3& a) {
  const double l = std::sqrt(dot(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}

}  // namespace

std::string Renders::failed(limner_status status, const char* what) {
  status_ = status;
  const std::string why = limner_last_error();
  if (why.find(path_) != std::string::npos) return why;
  return path_ + ": " + what + ": " + why;
}

Renders::~Renders() {
  limner_renderer_destroy(colour_);
  limner_renderer_destroy(ids_);
  limner_headless_destroy(headless_);
  limner_pack_close(pack_);
}

std::string Renders::open(const std::string& pack_path) {
  path_ = pack_path;
  if (limner_status st = limner_pack_open(pack_path.c_str(), &pack_); st != LIMNER_OK)
    return failed(st, "cannot open the pack");
  if (limner_status st = limner_pack_volume_info(pack_, &info_); st != LIMNER_OK) return failed(st, "volume info");
  const uint32_t count = limner_pack_object_count(pack_);
  centroids_.assign(count, {0, 0, 0, 0});
  // Voxel centroids from LABL (segmented packs); packs selecting objects by value range have none.
  auto reader = limner::PackReader::open(pack_path);
  if (!reader) {
    status_ = limner_status(reader.error().code);
    return reader.error().message;
  }
  auto labels = limner::read_labels(*reader, {info_.dims[0], info_.dims[1], info_.dims[2]}, count);
  if (labels) {
    const auto texels = labels->texels();
    size_t i = 0;
    for (uint32_t z = 0; z < info_.dims[2]; ++z)
      for (uint32_t y = 0; y < info_.dims[1]; ++y)
        for (uint32_t x = 0; x < info_.dims[0]; ++x, ++i)
          if (const uint8_t o = texels[i]; o > 0 && o <= count) {
            auto& c = centroids_[o - 1u];
            c[0] += x, c[1] += y, c[2] += z, c[3] += 1;
          }
  } else if (labels.error().code != limner::Errc::not_found) {
    status_ = limner_status(labels.error().code);
    return labels.error().message;
  }
  if (limner_status st = limner_headless_create(64, 64, &headless_); st != LIMNER_OK)
    return failed(st, "headless context");
  limner_renderer_options options{};
  if (limner_status st = limner_renderer_create(pack_, &options, &colour_); st != LIMNER_OK)
    return failed(st, "renderer");
  options.flags = LIMNER_RENDERER_OBJECT_IDS;
  if (limner_status st = limner_renderer_create(pack_, &options, &ids_); st != LIMNER_OK)
    return failed(st, "id renderer");
  for (limner_renderer* r : {colour_, ids_})
    if (limner_status st = limner_set_mode(r, LIMNER_MODE_SLICE); st != LIMNER_OK) return failed(st, "slice mode");
  return "";
}

std::string Renders::draw(limner_renderer* r, int w, int h, std::vector<uint8_t>& rgba) {
  rgba.resize(size_t(w) * size_t(h) * 4);
  if (limner_status st = limner_headless_resize(headless_, w, h); st != LIMNER_OK) return failed(st, "resize");
  if (limner_status st = limner_render(r, w, h); st != LIMNER_OK) return failed(st, "render");
  if (limner_status st = limner_headless_read_rgba(headless_, rgba.data()); st != LIMNER_OK)
    return failed(st, "read pixels");
  return "";
}

std::string Renders::render(uint32_t index, bool with_off, ObjectRenders& out) {
  const V3 spacing{info_.spacing[0], info_.spacing[1], info_.spacing[2]};
  const auto& c = centroids_[index];
  out.centre_from_labels = c[3] > 0;
  for (int a = 0; a < 3; ++a)
    out.centre[size_t(a)] = out.centre_from_labels ? (c[size_t(a)] / c[3] + 0.5) * spacing[size_t(a)]
                                                   : 0.5 * info_.dims[a] * spacing[size_t(a)];
  const std::pair<const char*, V3> planes[4] = {
      {"sagittal", {1, 0, 0}}, {"coronal", {0, 1, 0}}, {"axial", {0, 0, 1}}, {"oblique", normalize({1, 1, 1})}};
  out.planes.clear();
  for (const auto& [name, normal] : planes) {
    PlaneRender p;
    p.name = name;
    bool empty = false;
    if (std::string e = render_plane(index, out.centre, normal, with_off, p, empty); !e.empty()) return e;
    if (!empty) out.planes.push_back(std::move(p));
  }
  return "";
}

std::string Renders::render_plane(uint32_t index, const V3& point, const V3& normal, bool with_off, PlaneRender& out,
                                  bool& empty) {
  const V3 ext{info_.dims[0] * double(info_.spacing[0]), info_.dims[1] * double(info_.spacing[1]),
               info_.dims[2] * double(info_.spacing[2])};
  const double largest = std::max({ext[0], ext[1], ext[2]}), diagonal = std::sqrt(dot(ext, ext));
  const float p[3] = {float(point[0]), float(point[1]), float(point[2])};
  const float n[3] = {float(normal[0]), float(normal[1]), float(normal[2])};
  for (limner_renderer* r : {colour_, ids_})
    if (limner_status st = limner_set_plane(r, p, n); st != LIMNER_OK) return failed(st, "plane");

  // 1. Where the object lies on the plane: a coarse id render framing the volume's diagonal.
  std::vector<uint8_t> coarse;
  if (limner_status st = limner_set_slice_view(ids_, 0, 0, float(largest / diagonal), 0); st != LIMNER_OK)
    return failed(st, "view");
  if (std::string e = draw(ids_, kCoarse, kCoarse, coarse); !e.empty()) return e;
  const double half = 0.5 * diagonal, px = 2 * half / kCoarse;  // mm per coarse pixel
  double lo[2] = {1e30, 1e30}, hi[2] = {-1e30, -1e30}, sum[2] = {0, 0}, count = 0;
  for (int y = 0; y < kCoarse; ++y)
    for (int x = 0; x < kCoarse; ++x)
      if (coarse[(size_t(y) * kCoarse + size_t(x)) * 4] == index + 1) {
        const double at[2] = {((x + 0.5) / (kCoarse / 2) - 1) * half, (1 - (y + 0.5) / (kCoarse / 2)) * half};
        for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], at[a]), hi[a] = std::max(hi[a], at[a]), sum[a] += at[a];
        count += 1;
      }
  empty = count == 0;
  if (empty) return "";

  // 2. The crop at 8 px per voxel: the extent plus a coarse pixel each side, at most 1024 px;
  // a longer side is centred on the object's mean position, kept inside its extent.
  const double mm = std::min({info_.spacing[0], info_.spacing[1], info_.spacing[2]}) / kPixelsPerVoxel;
  int size[2];
  double centre[2];
  for (int a = 0; a < 2; ++a) {
    lo[a] -= px, hi[a] += px;
    const double span = (hi[a] - lo[a]) / mm;
    size[a] = std::clamp(int(std::ceil(span)), 16, kMaxPlanePixels);
    centre[a] = span <= kMaxPlanePixels
                    ? 0.5 * (lo[a] + hi[a])
                    : std::clamp(sum[a] / count, lo[a] + 0.5 * size[a] * mm, hi[a] - 0.5 * size[a] * mm);
  }
  out.w = size[0], out.h = size[1];
  // zoom 1 frames the largest extent in the shorter image side (renderer.cpp)
  const float zoom = float(0.5 * largest / (0.5 * std::min(out.w, out.h) * mm));
  for (limner_renderer* r : {colour_, ids_})
    if (limner_status st = limner_set_slice_view(r, float(centre[0]), float(centre[1]), zoom, 0); st != LIMNER_OK)
      return failed(st, "view");

  // 3. Shown, as ids, and hidden.
  limner_object_params params{};
  if (limner_status st = limner_get_object_params(colour_, index, &params); st != LIMNER_OK)
    return failed(st, "object params");
  limner_object_params shown = params, hidden = params;
  shown.visible = 1, hidden.visible = 0;
  std::string e;
  if (limner_status st = limner_set_object_params(colour_, index, &shown); st != LIMNER_OK)
    return failed(st, "object params");
  e = draw(colour_, out.w, out.h, out.on);
  if (e.empty()) e = draw(ids_, out.w, out.h, out.ids);
  if (e.empty() && with_off) {
    if (limner_status st = limner_set_object_params(colour_, index, &hidden); st != LIMNER_OK)
      return failed(st, "object params");
    e = draw(colour_, out.w, out.h, out.off);
  }
  if (limner_status st = limner_set_object_params(colour_, index, &params); st != LIMNER_OK && e.empty())
    return failed(st, "object params");
  return e;
}

}  // namespace looks_like
