// outline_bench: are object outlines drawn or staircases? Renders axis slices of each pack at
// 8 px per voxel (through voxel centres, pixel edges on the voxel faces) in object-id mode, once
// with the nearest-voxel label lookup (LIMNER_RENDERER_NEAREST_OBJECTS, the old renderer) and
// once with the pack's BNDY boundary field, on the same context in the same run. Prints:
//  - grid share: of the pixel edges where the object changes (4-neighbours), the share lying on
//    a voxel face line. A staircase puts all of them there; a smooth outline about 1/8.
//  - area ratio per object: its pixels with the field over its pixels with nearest labels (= its
//    voxel area in those slices).
//
//   outline_bench [PACK ...]   (default: out/brain.limner out/abdomen.limner; see README.md)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "limner/limner.h"
#include "renderer_flags.h"

namespace {

constexpr int kPixelsPerVoxel = 8;

struct Counts {
  uint64_t edges = 0, on_grid = 0;
  std::map<int, uint64_t> area;  // object index + 1 -> pixels
};

bool ok(limner_status st, const char* what) {
  if (st == LIMNER_OK) return true;
  std::fprintf(stderr, "outline_bench: %s: %s\n", what, limner_last_error());
  return false;
}

void measure(const std::vector<uint8_t>& rgba, int w, int h, Counts& c) {
  auto id = [&](int x, int y) { return int(rgba[(size_t(y) * size_t(w) + size_t(x)) * 4]); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int o = id(x, y);
      if (o) ++c.area[o];
      if (x + 1 < w && id(x + 1, y) != o) {
        ++c.edges;
        c.on_grid += (x + 1) % kPixelsPerVoxel == 0;
      }
      if (y + 1 < h && id(x, y + 1) != o) {
        ++c.edges;
        c.on_grid += (y + 1) % kPixelsPerVoxel == 0;
      }
    }
}

// Renders axis slice `axis` through voxel centre `k` at 8 px per voxel into `c`.
bool render_slice(limner_pack* pack, limner_headless* headless, uint32_t flags, int axis, uint32_t k, Counts& c) {
  limner_volume_info vi{};
  if (!ok(limner_pack_volume_info(pack, &vi), "volume info")) return false;
  // The renderer's slice axes: x-plane (y, z), y-plane (x, z), z-plane (x, y).
  const int ua = axis == 0 ? 1 : 0, va = axis == 2 ? 1 : 2;
  const int w = int(vi.dims[ua]) * kPixelsPerVoxel, h = int(vi.dims[va]) * kPixelsPerVoxel;
  float largest = 0;
  for (int a = 0; a < 3; ++a) largest = std::max(largest, vi.dims[a] * vi.spacing[a]);
  const float eu = vi.dims[ua] * vi.spacing[ua], ev = vi.dims[va] * vi.spacing[va];
  const float zoom = w >= h ? largest / ev : largest / eu;
  limner_renderer_options options{};
  options.flags = flags | LIMNER_RENDERER_OBJECT_IDS;
  limner_renderer* r = nullptr;
  if (!ok(limner_headless_resize(headless, w, h), "resize") ||
      !ok(limner_renderer_create(pack, &options, &r), "renderer"))
    return false;
  bool good = ok(limner_set_mode(r, LIMNER_MODE_SLICE), "mode") &&
              ok(limner_set_plane_axis(r, axis, (float(k) + 0.5f) / float(vi.dims[axis])), "plane") &&
              ok(limner_set_slice_view(r, 0, 0, zoom, 0), "view") && ok(limner_render(r, w, h), "render");
  std::vector<uint8_t> rgba(size_t(w) * size_t(h) * 4);
  good = good && ok(limner_headless_read_rgba(headless, rgba.data()), "read");
  limner_renderer_destroy(r);
  if (good) measure(rgba, w, h, c);
  return good;
}

bool bench_pack(const std::string& path, limner_headless* headless) {
  limner_pack* pack = nullptr;
  if (!ok(limner_pack_open(path.c_str(), &pack), path.c_str())) {
    std::fprintf(stderr,
                 "  bake it first: limner-bake bake samples/brain/brain.json --out out/brain.limner, "
                 "limner-bake bake bench/outline/abdomen.json --out out/abdomen.limner\n");
    return false;
  }
  limner_volume_info vi{};
  limner_pack_volume_info(pack, &vi);
  Counts nearest, smooth;
  std::printf("%s (%u x %u x %u): axial slices z = 35%%, 50%%, 65%%, coronal y = 50%%\n", path.c_str(), vi.dims[0],
              vi.dims[1], vi.dims[2]);
  const int axes[4] = {2, 2, 2, 1};
  const float where[4] = {0.35f, 0.5f, 0.65f, 0.5f};
  bool good = true;
  for (int s = 0; s < 4 && good; ++s) {
    const uint32_t k = uint32_t(where[s] * float(vi.dims[axes[s]]));
    good = render_slice(pack, headless, LIMNER_RENDERER_NEAREST_OBJECTS, axes[s], k, nearest) &&
           render_slice(pack, headless, 0, axes[s], k, smooth);
  }
  if (good) {
    auto share = [](const Counts& c) { return c.edges ? double(c.on_grid) / double(c.edges) : 0.0; };
    std::printf("  grid share of boundary edges: nearest %.3f, boundary field %.3f (%llu vs %llu edges)\n",
                share(nearest), share(smooth), (unsigned long long)nearest.edges, (unsigned long long)smooth.edges);
    std::printf("  %-16s %12s %12s %8s\n", "object", "voxel px", "field px", "ratio");
    double worst = 1;
    for (const auto& [o, px] : nearest.area) {
      char name[64] = "?";
      limner_object_info info{};
      if (limner_pack_object_info(pack, uint32_t(o - 1), &info) == LIMNER_OK)
        std::snprintf(name, sizeof name, "%s", info.name);
      const uint64_t f = smooth.area.count(o) ? smooth.area.at(o) : 0;
      const double ratio = double(f) / double(px);
      if (std::abs(ratio - 1) > std::abs(worst - 1)) worst = ratio;
      std::printf("  %-16s %12llu %12llu %8.3f\n", name, (unsigned long long)px, (unsigned long long)f, ratio);
    }
    std::printf("  worst area ratio %.3f\n", worst);
  }
  limner_pack_close(pack);
  return good;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> packs;
  for (int i = 1; i < argc; ++i) packs.emplace_back(argv[i]);
  if (packs.empty()) packs = {"out/brain.limner", "out/abdomen.limner"};
  limner_headless* headless = nullptr;
  if (!ok(limner_headless_create(64, 64, &headless), "headless context")) return 1;
  std::printf("outline_bench on %s, %d px per voxel\n", limner_headless_description(headless), kPixelsPerVoxel);
  int failed = 0;
  for (const auto& p : packs) failed += !bench_pack(p, headless);
  limner_headless_destroy(headless);
  return failed ? 1 : 0;
}
