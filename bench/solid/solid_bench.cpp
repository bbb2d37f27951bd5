// solid_bench: where the 3D sample's structure comes from, measured three ways on real data.
//   paper:   a box of the scan, recoloured from the example (Eq. 1-3), as the bake did before;
//   example: a solid synthesized from the example alone;
//   guided:  a solid from the example, guided by the recoloured scan box.
// Per example and method: seconds, looks-like of the sample's slices (6 planes, 2 px per texel;
// the measure of bench/looks_like, 1 = a flat colour) and of the texture its cubes compose
// (the same planes), the cube set's worst seams at every
// offset and its autocorrelation excess at C and 2C over the sample's, and the dependence of the
// colour on the scan value (1 - within-bin variance / total, 64 quantile bins).
//
//   solid_bench [--quick] [--example IMAGE] [--write DIR] [--band B] [--colours K] [--factor F]
//     --quick: the first example only; --example: this image (whole) instead of the four;
//     --band, --colours: the cube synthesis's face volume depth and colours per axis (3, 81 cubes);
//     --factor: F given example pixels per working pixel instead of the bake's choice;
//     --write: axial slices, 4 px per texel, to look at beside the example: of each sample
//              (DIR/EXAMPLE_METHOD_sample.ppm) and of the texture its cubes compose, on a plane
//              of cube faces (_faces.ppm: every cube there shows its face volume) and half a cube
//              off it (_middle.ppm)
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "limner/color_transfer.h"
#include "limner/cubes.h"
#include "limner/solid.h"
#include "limner/volume.h"
#include "looks_like.h"
#include "pipeline/pipeline_internal.h"

using namespace limner;

namespace {

struct Example {
  const char* name;
  std::string path;
  std::array<int, 4> crop;  // w = 0: the whole image
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

looks_like::Image8 to_image8(const Image& im) {
  looks_like::Image8 out{im.width, im.height, std::vector<uint8_t>(im.rgb.size())};
  for (size_t i = 0; i < im.rgb.size(); ++i) out.rgb[i] = uint8_t(std::lround(std::clamp(im.rgb[i], 0.0f, 1.0f) * 255));
  return out;
}

// Six axis-aligned slices (at 1/4 and 1/2 of each axis), each texel 2x2 pixels.
std::vector<looks_like::Region> slices(const Volume& v) {
  std::vector<looks_like::Region> out;
  const auto d = v.grid.dims;
  for (int axis = 0; axis < 3; ++axis)
    for (int64_t at : {d[size_t(axis)] / 4, d[size_t(axis)] / 2}) {
      const int u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
      looks_like::Region r;
      r.w = int(d[size_t(u)]) * 2, r.h = int(d[size_t(w)]) * 2;
      r.rgb.resize(size_t(r.w) * size_t(r.h) * 3);
      r.mask.assign(size_t(r.w) * size_t(r.h), 1);
      for (int y = 0; y < r.h; ++y)
        for (int x = 0; x < r.w; ++x) {
          int64_t p[3];
          p[axis] = at, p[u] = x / 2, p[w] = y / 2;
          const float* c = v.data.data() + size_t(v.grid.index(p[0], p[1], p[2])) * 3;
          std::copy_n(c, 3, r.rgb.data() + (size_t(y) * size_t(r.w) + size_t(x)) * 3);
        }
      out.push_back(std::move(r));
    }
  return out;
}

// Share of the colour variance explained by the scan value: 64 bins of equal count.
double dependence(const Volume& scan, const Volume& rgb) {
  const size_t n = size_t(rgb.grid.voxel_count());
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
  auto value = [&](uint32_t i) {
    const auto d = rgb.grid.dims;
    const int64_t x = int64_t(i) % d[0], y = int64_t(i) / d[0] % d[1], z = int64_t(i) / (d[0] * d[1]);
    return scan.data[size_t(scan.grid.index(x, y, z))];
  };
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return value(a) < value(b); });
  double mean[3] = {0, 0, 0}, total = 0, within = 0;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) mean[c] += rgb.data[i * 3 + size_t(c)] / double(n);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) total += std::pow(rgb.data[i * 3 + size_t(c)] - mean[c], 2);
  for (size_t b = 0; b < 64; ++b) {
    const size_t lo = b * n / 64, hi = (b + 1) * n / 64;
    double m[3] = {0, 0, 0};
    for (size_t k = lo; k < hi; ++k)
      for (int c = 0; c < 3; ++c) m[c] += rgb.data[size_t(order[k]) * 3 + size_t(c)] / double(hi - lo);
    for (size_t k = lo; k < hi; ++k)
      for (int c = 0; c < 3; ++c) within += std::pow(rgb.data[size_t(order[k]) * 3 + size_t(c)] - m[c], 2);
  }
  return total > 0 ? 1.0 - within / total : 0.0;
}

std::string write_dir;
CubeSynthesisOptions cube_options;  // the bake's defaults but for the bench's switches

// The axial slice z of an RGB volume, each texel 4x4 pixels, as a binary PPM.
void write_slice(const Volume& v, int64_t z, const std::string& path) {
  const auto d = v.grid.dims;
  const int w = int(d[0]) * 4, h = int(d[1]) * 4;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return;
  std::fprintf(f, "P6\n%d %d\n255\n", w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float* c = v.data.data() + size_t(v.grid.index(x / 4, y / 4, z)) * 3;
      for (int k = 0; k < 3; ++k) std::fputc(int(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255)), f);
    }
  std::fclose(f);
}

std::string file_name(const char* example, const char* method) {
  std::string n = std::string(example) + "_" + method;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return write_dir + "/" + n;
}

void report(const char* example, const char* method, double seconds, const Volume& sample, const Image& ex,
            const Volume* scan) {
  const auto figure = looks_like::measure(to_image8(ex), slices(sample));
  CubeSynthesisOptions co = cube_options;
  co.cube_size = 16, co.seed = 7;
  auto set = synthesize_cubes(sample, co);
  double face = 0, edge = 0, ac_c = 0, ac_2c = 0;
  looks_like::Figure composed_figure;
  if (set.ok()) {
    auto tiling = tiling_for({128, 128, 128}, 16, 3, 11);
    auto tex = compose(*set, *tiling, {128, 128, 128}, 16);
    const TextureProbe p = probe_texture(*tex, 16);
    if (!write_dir.empty()) {
      write_slice(sample, sample.grid.dims[2] / 2, file_name(example, method) + "_sample.ppm");
      write_slice(*tex, 64, file_name(example, method) + "_faces.ppm");
      write_slice(*tex, 64 + 8, file_name(example, method) + "_middle.ppm");
    }
    composed_figure = looks_like::measure(to_image8(ex), slices(*tex));
    face = p.worst_face, edge = p.worst_edge;
    ac_c = p.autocorrelation_c - autocorrelation(sample, 16);
    ac_2c = p.autocorrelation_2c - autocorrelation(sample, 32);
  }
  auto shown = [](const looks_like::Figure& f) {
    return f.measured ? std::to_string(f.looks_like).substr(0, 5) : "n/a";
  };
  std::printf("| %s | %s | %.1f | %s | %s | %.2f / %.2f | %+.2f / %+.2f | %s |\n", example, method, seconds,
              shown(figure).c_str(), shown(composed_figure).c_str(), face, edge, ac_c, ac_2c,
              scan ? std::to_string(dependence(*scan, sample)).substr(0, 4).c_str() : "");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  cube_options.colours = 3;
  bool quick = false;
  std::string only;
  int factor = 0;  // 0: the bake's choice of working scale
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[i], "--example") == 0 && i + 1 < argc)
      only = argv[++i];
    else if (std::strcmp(argv[i], "--write") == 0 && i + 1 < argc)
      write_dir = argv[++i];
    else if (std::strcmp(argv[i], "--factor") == 0 && i + 1 < argc)
      factor = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--band") == 0 && i + 1 < argc)
      cube_options.band_depth = float(std::atof(argv[++i]));
    else if (std::strcmp(argv[i], "--colours") == 0 && i + 1 < argc)
      cube_options.colours = std::atoi(argv[++i]);
    else {
      std::fprintf(
          stderr,
          "usage: solid_bench [--quick] [--example IMAGE] [--write DIR] [--band B] [--colours K] [--factor F]\n");
      return 2;
    }
  }
  const std::string data = LIMNER_SHARED_DATA;
  std::vector<Example> examples = {
      {"H&E, gland and stroma", data + "/colour/cptac_brca_he_wsi_1680x1547.png", {1120, 700, 300, 300}},
      {"H&E, stroma", data + "/colour/cptac_brca_he_wsi_1680x1547.png", {1230, 560, 170, 170}},
      {"photo: water", data + "/textures/embark_unsplash_1.jpg", {0, 0, 0, 0}},
      {"photo: smoke", data + "/textures/embark_unsplash_2.jpg", {0, 0, 0, 0}},
  };
  if (!only.empty()) examples = {{"example", only, {0, 0, 0, 0}}};
  auto scan_volume = read_volume("/usr/share/mricron/templates/ch2.nii.gz");  // the sample's MRI (mricron-data)
  if (!scan_volume.ok()) {
    std::fprintf(stderr, "solid_bench: %s\n", scan_volume.error().message.c_str());
    return 3;
  }
  const Volume scan = crop(*scan_volume, Box{{58, 80, 60}, {64, 64, 64}});  // grey and white matter, sulci
  std::printf(
      "| example | method | s | looks like: sample | its cubes | worst seam face / edge | AC excess C / 2C | "
      "dependence "
      "|\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Example& e : examples) {
    auto full = read_image(e.path);
    if (!full.ok()) {
      std::fprintf(stderr, "solid_bench: %s\n", full.error().message.c_str());
      return 3;
    }
    ExampleSpec spec;
    spec.image = e.path;
    if (factor > 0) spec.pixel_mm = 0.5f * scan.grid.spacing[0] / float(factor);  // F given pixels per working pixel
    if (e.crop[2] > 0) {
      Image c;
      c.width = e.crop[2], c.height = e.crop[3];
      for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width * 3; ++x)
          c.rgb.push_back(full->rgb[(size_t(e.crop[1] + y) * size_t(full->width) + size_t(e.crop[0])) * 3 + size_t(x)]);
      *full = std::move(c);
    }
    auto working = detail::working_example(*full, spec, scan.grid);
    if (!working.ok()) return 1;
    const Image shrunk = shrink_example(*full, 65536);

    auto t = std::chrono::steady_clock::now();
    TransferOptions to;
    auto paper = transfer_colors(scan, {}, shrunk, to);
    const double paper_seconds = seconds_since(t);
    if (!paper.ok()) return 1;
    report(e.name, "paper (scan recoloured)", paper_seconds, *paper, working->image, &scan);

    SolidReport sr;
    detail::SharedExample unshared;  // its unguided and guided slots: each solid prepares its own
    t = std::chrono::steady_clock::now();
    auto solid = detail::example_solid(*working, 64, 5, nullptr, unshared, sr);
    if (!solid.ok()) return 1;
    report(e.name, "example", seconds_since(t), *solid, working->image, &scan);

    t = std::chrono::steady_clock::now();
    auto guided = detail::example_solid(*working, 0, 5, &*paper, unshared, sr);
    if (!guided.ok()) return 1;
    report(e.name, "guided", seconds_since(t) + paper_seconds, *guided, working->image, &scan);
    if (quick) break;
  }
  return 0;
}
