// lattice_bench: does a viewer see the Wang cube grid in a slice? Renders axial slices of a pack
// at 8 px per voxel (pixel edges on voxel faces), once with the pack's lookup and once with the
// 1.0 lookup that stops half a texel inside every cube (LIMNER_RENDERER_CLAMP_CUBES), on one
// context in one run. For a period P in pixels, the gradient energy of a pixel column pair
// (x, x+1) is the mean squared colour difference over pixel pairs inside one textured object;
// the score of P is the energy at phase 0 (pairs with x + 1 a multiple of P) over the median
// energy over all phases, along x and along y. A cube lattice shows as a score well above 1 at
// the cube period 8r (r = render scale in voxels); unrelated periods show the noise level.
//
//   lattice_bench [PACK ...]   (default: out/brain.limner)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "limner/limner.h"
#include "limner/pack.h"
#include "renderer_flags.h"

namespace {

constexpr int kPixelsPerVoxel = 8;

bool ok(limner_status st, const char* what) {
  if (st == LIMNER_OK) return true;
  std::fprintf(stderr, "lattice_bench: %s: %s\n", what, limner_last_error());
  return false;
}

struct Slice {
  int w = 0, h = 0;
  std::vector<uint8_t> rgba, ids;
};

// Axial slice through voxel centre k at 8 px per voxel; `ids` from an object-id render.
bool render(limner_pack* pack, limner_headless* headless, uint32_t flags, uint32_t k, Slice& s) {
  limner_volume_info vi{};
  if (!ok(limner_pack_volume_info(pack, &vi), "volume info")) return false;
  s.w = int(vi.dims[0]) * kPixelsPerVoxel, s.h = int(vi.dims[1]) * kPixelsPerVoxel;
  float largest = 0;
  for (int a = 0; a < 3; ++a) largest = std::max(largest, vi.dims[a] * vi.spacing[a]);
  const float zoom = s.w >= s.h ? largest / (vi.dims[1] * vi.spacing[1]) : largest / (vi.dims[0] * vi.spacing[0]);
  for (int pass = 0; pass < 2; ++pass) {
    limner_renderer_options options{};
    options.flags = flags | (pass ? uint32_t(LIMNER_RENDERER_OBJECT_IDS) : 0u);
    limner_renderer* r = nullptr;
    if (!ok(limner_headless_resize(headless, s.w, s.h), "resize") ||
        !ok(limner_renderer_create(pack, &options, &r), "renderer"))
      return false;
    bool good = ok(limner_set_mode(r, LIMNER_MODE_SLICE), "mode") &&
                ok(limner_set_plane_axis(r, 2, (float(k) + 0.5f) / float(vi.dims[2])), "plane") &&
                ok(limner_set_slice_view(r, 0, 0, zoom, 0), "view") && ok(limner_render(r, s.w, s.h), "render");
    std::vector<uint8_t>& out = pass ? s.ids : s.rgba;
    out.resize(size_t(s.w) * size_t(s.h) * 4);
    good = good && ok(limner_headless_read_rgba(headless, out.data()), "read");
    limner_renderer_destroy(r);
    if (!good) return false;
  }
  return true;
}

// Energy per phase of period P along x (axis 0) or y (axis 1), accumulated over slices.
// Only pairs inside object `only` (index + 1) when it is not 0.
void accumulate(const Slice& s, int axis, int period, std::vector<double>& sum, std::vector<double>& count,
                int only = 0) {
  sum.resize(size_t(period), 0.0);
  count.resize(size_t(period), 0.0);
  for (int y = 0; y + (axis == 1) < s.h; ++y)
    for (int x = 0; x + (axis == 0) < s.w; ++x) {
      const size_t a = (size_t(y) * size_t(s.w) + size_t(x)) * 4;
      const size_t b = axis == 0 ? a + 4 : a + size_t(s.w) * 4;
      if (s.ids[a] == 0 || s.ids[a] != s.ids[b] || (only && s.ids[a] != only)) continue;
      double e = 0;
      for (int c = 0; c < 3; ++c)
        e += (double(s.rgba[a + size_t(c)]) - s.rgba[b + size_t(c)]) *
             (double(s.rgba[a + size_t(c)]) - s.rgba[b + size_t(c)]);
      const int phase = ((axis == 0 ? x : y) + 1) % period;
      sum[size_t(phase)] += e;
      count[size_t(phase)] += 1;
    }
}

// Energy at `phase` over the median energy of all phases (every `step`-th phase from `phase`
// when step > 1: e.g. the other voxel boundaries, to keep the voxel grid out of a cube score).
double score(const std::vector<double>& sum, const std::vector<double>& count, int phase, int step = 1) {
  std::vector<double> e;
  for (size_t i = 0; i < sum.size(); ++i) e.push_back(count[i] > 0 ? sum[i] / count[i] : 0.0);
  std::vector<double> sorted;
  for (size_t i = size_t(phase) % size_t(step); i < e.size(); i += size_t(step)) sorted.push_back(e[i]);
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  return median > 0 ? e[size_t(phase) % e.size()] / median : 0.0;
}

bool bench_pack(const std::string& path, limner_headless* headless) {
  limner_pack* pack = nullptr;
  if (!ok(limner_pack_open(path.c_str(), &pack), path.c_str())) {
    std::fprintf(stderr, "  bake it first: limner-bake bake samples/brain/brain.json --out out/brain.limner\n");
    return false;
  }
  limner_volume_info vi{};
  limner_pack_volume_info(pack, &vi);
  // The cube period: the first textured object's render scale (voxels per cube), in pixels.
  int scale = 0;
  if (auto reader = limner::PackReader::open(path); reader.ok())
    if (const auto* objs = reader->find(limner::pack::kKindObjects))
      if (auto data = reader->read(*objs, true); data.ok() && objs->dims[0] > 0) {
        const size_t record = data->size() / objs->dims[0];
        for (size_t i = 0; i < objs->dims[0] && scale == 0; ++i) {
          limner::pack::ObjectParams o{};
          std::memcpy(&o, data->bytes().data() + i * record, sizeof o);
          if ((o.flags & limner::pack::kObjectHasCubes) && o.render_scale > 0) scale = int(std::lround(o.render_scale));
        }
      }
  if (scale <= 0) {
    std::fprintf(stderr, "lattice_bench: %s has no textured object\n", path.c_str());
    limner_pack_close(pack);
    return false;
  }
  const int cube_period = scale * kPixelsPerVoxel;
  // Unrelated periods: between 1.2 and 1.8 cube periods (away from its multiples) and coprime with
  // it and with the voxel (a shared factor would pick up part of the lattice or the voxel grid).
  std::vector<int> periods = {cube_period, kPixelsPerVoxel};
  for (int p = cube_period * 6 / 5 + 1; int(periods.size()) < 5; p += std::max(3, cube_period / 5)) {
    int a = p, b = cube_period * kPixelsPerVoxel;
    while (b) std::swap(a %= b, b);
    if (a == 1) periods.push_back(p);
  }
  std::printf("%s (%u x %u x %u): axial slices z = 35%%, 50%%, 65%% at %d px per voxel, cube period %d px\n",
              path.c_str(), vi.dims[0], vi.dims[1], vi.dims[2], kPixelsPerVoxel, cube_period);
  std::printf(
      "| lookup | axis | cube period %d px | same, over the other voxel boundaries | voxel period %d px | unrelated %d "
      "px | %d px | %d px |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|\n",
      periods[0], periods[1], periods[2], periods[3], periods[4]);
  const uint32_t flags[2] = {0u, uint32_t(LIMNER_RENDERER_CLAMP_CUBES)};
  const char* names[2] = {"pack (gutter)", "1.0 (clamp inside cubes)"};
  bool good = true;
  for (int f = 0; f < 2 && good; ++f) {
    std::vector<Slice> slices;
    for (float where : {0.35f, 0.5f, 0.65f}) {
      Slice s;
      good = good && render(pack, headless, flags[f], uint32_t(where * float(vi.dims[2])), s);
      slices.push_back(std::move(s));
    }
    for (int axis = 0; axis < 2 && good; ++axis) {
      std::printf("| %s | %c |", names[f], axis == 0 ? 'x' : 'y');
      for (size_t i = 0; i < periods.size(); ++i) {
        const int p = periods[i];
        std::vector<double> sum, count;
        for (const Slice& s : slices) accumulate(s, axis, p, sum, count);
        // Image rows run from the top: voxel row y = 0 is the image's last row, so the cube
        // boundaries fall at phase h mod P along y (and 0 along x).
        const int phase = axis == 0 ? 0 : slices[0].h % p;
        std::printf(" %.2f |", score(sum, count, phase));
        if (i == 0) std::printf(" %.2f |", score(sum, count, phase, kPixelsPerVoxel));
      }
      std::printf("\n");
    }
    if (f == 0 && good) {  // per object, at the cube period: where a remaining lattice comes from
      std::printf("per object, cube period over the other voxel boundaries (x / y):");
      for (uint32_t o = 0; o < limner_pack_object_count(pack); ++o) {
        double sc[2];
        for (int axis = 0; axis < 2; ++axis) {
          std::vector<double> sum, count;
          for (const Slice& s : slices) accumulate(s, axis, cube_period, sum, count, int(o + 1));
          sc[axis] = score(sum, count, axis == 0 ? 0 : slices[0].h % cube_period, kPixelsPerVoxel);
        }
        limner_object_info info{};
        limner_pack_object_info(pack, o, &info);
        std::printf(" %s %.2f / %.2f;", info.name, sc[0], sc[1]);
      }
      std::printf("\n");
    }
  }
  limner_pack_close(pack);
  return good;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> packs;
  for (int i = 1; i < argc; ++i) packs.emplace_back(argv[i]);
  if (packs.empty()) packs = {"out/brain.limner"};
  limner_headless* headless = nullptr;
  if (!ok(limner_headless_create(64, 64, &headless), "headless context")) return 1;
  std::printf("lattice_bench on %s; target: cube period score <= 1.10\n", limner_headless_description(headless));
  std::printf(
      "(a period that is a multiple of the voxel also sees the voxel grid, whatever the cubes do: the second\n"
      " column compares the cube boundaries with the other voxel boundaries only)\n");
  int failed = 0;
  for (const auto& p : packs) failed += !bench_pack(p, headless);
  limner_headless_destroy(headless);
  return failed ? 1 : 0;
}
