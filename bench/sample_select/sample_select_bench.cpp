// sample_select_bench: `sample: auto` on a recipe's objects, the whole-dataset feature search
// against the previous method (the near-largest boxes inside the object's own region, picked by
// luminance mean, sigma and histogram), in the same run. Per object: the chosen box, its feature
// distance, inside fraction and pass, and the seconds of each method; the shared cell build is
// timed apart (the bake does it once per sample volume).
// --png DIR writes, per object, the volume's slice through the box centre (z), the region in red
// and the box outline in green, to look at what was chosen.
// Usage: sample_select_bench [RECIPE.json ...] [--cube N] [--png DIR]
// Default: samples/brain/brain.json, tests/pipeline/cortex16.json, bench/sample_select/engine16.json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <zlib.h>

#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "pipeline/pipeline_internal.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string box_text(const limner::Box& b) {
  if (b.voxel_count() == 0) return "refused";
  char s[64];
  std::snprintf(s, sizeof(s), "%lldx%lldx%lld at (%lld,%lld,%lld)", (long long)b.size[0], (long long)b.size[1],
                (long long)b.size[2], (long long)b.origin[0], (long long)b.origin[1], (long long)b.origin[2]);
  return s;
}

// The previous method's statistics: mean, sigma and a 32-bin histogram of luminance in [0,1].
struct OldStats {
  double mean = 0, sigma = 0;
  std::array<double, 32> h{};
  void add(double v) {
    v = std::clamp(v, 0.0, 1.0);
    mean += v, sigma += v * v, h[std::min<size_t>(31, size_t(v * 32))] += 1;
  }
  void finish(double n) {
    if (n <= 0) return;
    mean /= n, sigma = std::sqrt(std::max(0.0, sigma / n - mean * mean));
    for (double& x : h) x /= n;
  }
  double distance(const OldStats& o) const {
    double l1 = 0;
    for (size_t i = 0; i < h.size(); ++i) l1 += std::abs(h[i] - o.h[i]);
    return std::abs(mean - o.mean) + std::abs(sigma - o.sigma) + 0.5 * l1;
  }
};

limner::Box old_method(const limner::FeatureField& f, std::span<const uint8_t> region, int64_t C,
                       const limner::Image* ex) {
  const auto boxes = limner::near_largest_boxes({f.dims, region}, {2 * C, 2 * C, 2 * C}, 0.9, 32);
  if (boxes.empty() || !ex) return boxes.empty() ? limner::Box{} : boxes.front();
  OldStats target;
  double n = 0;
  for (size_t i = 0; i < size_t(ex->width) * size_t(ex->height); ++i)
    if (ex->mask.empty() || ex->mask[i])
      target.add(0.2126 * ex->rgb[3 * i] + 0.7152 * ex->rgb[3 * i + 1] + 0.0722 * ex->rgb[3 * i + 2]), n += 1;
  target.finish(n);
  size_t best = 0;
  double best_d = 1e300;
  for (size_t b = 0; b < boxes.size(); ++b) {
    OldStats s;
    const limner::Box& x = boxes[b];
    for (int64_t k = x.origin[2]; k < x.origin[2] + x.size[2]; ++k)
      for (int64_t j = x.origin[1]; j < x.origin[1] + x.size[1]; ++j)
        for (int64_t i = x.origin[0]; i < x.origin[0] + x.size[0]; ++i)
          s.add(f.values[size_t((k * f.dims[1] + j) * f.dims[0] + i)]);
    s.finish(double(x.voxel_count()));
    if (const double d = s.distance(target); d < best_d) best_d = d, best = b;
  }
  return boxes[best];
}

// An 8-bit RGB PNG: one IDAT, filter 0 on every row.
void write_png(const std::string& file, int64_t w, int64_t h, const std::vector<uint8_t>& rgb) {
  std::vector<uint8_t> raw;
  for (int64_t y = 0; y < h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + y * w * 3, rgb.begin() + (y + 1) * w * 3);
  }
  uLongf size = compressBound(uLong(raw.size()));
  std::vector<uint8_t> z(size);
  compress(z.data(), &size, raw.data(), uLong(raw.size()));
  z.resize(size);
  std::ofstream out(file, std::ios::binary);
  auto be32 = [&](uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.put(char(v >> s));
  };
  auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
    be32(uint32_t(data.size()));
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.write(reinterpret_cast<const char*>(body.data()), std::streamsize(body.size()));
    be32(uint32_t(crc32(0, body.data(), uInt(body.size()))));
  };
  out.write("\x89PNG\r\n\x1a\n", 8);
  std::vector<uint8_t> ihdr;
  for (uint32_t v : {uint32_t(w), uint32_t(h)})
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back(uint8_t(v >> s));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
}

// The slice through the box centre (z), 2 px per voxel: the region red, the box outline green.
void write_slice(const std::string& file, const limner::FeatureField& f, std::span<const uint8_t> region,
                 const limner::Box& b) {
  const int64_t X = f.dims[0], Y = f.dims[1], z = b.origin[2] + b.size[2] / 2;
  std::vector<uint8_t> rgb;
  for (int64_t py = 2 * Y - 1; py >= 0; --py)  // +y up
    for (int64_t px = 0; px < 2 * X; ++px) {
      const int64_t x = px / 2, y = py / 2;
      const size_t i = size_t((z * Y + y) * X + x);
      const double g = std::clamp(double(f.values[i]), 0.0, 1.0) * 255.0;
      double c[3] = {g, g, g};
      if (region[i]) c[0] = 0.5 * g + 127, c[1] = c[2] = 0.5 * g;
      const bool in_x = x >= b.origin[0] && x < b.origin[0] + b.size[0];
      const bool in_y = y >= b.origin[1] && y < b.origin[1] + b.size[1];
      const bool edge = (in_x && (y == b.origin[1] || y == b.origin[1] + b.size[1] - 1)) ||
                        (in_y && (x == b.origin[0] || x == b.origin[0] + b.size[0] - 1));
      if (edge) c[0] = 0, c[1] = 255, c[2] = 0;
      for (double v : c) rgb.push_back(uint8_t(v));
    }
  write_png(file, 2 * X, 2 * Y, rgb);
}

std::string g_png_dir;

int run(const std::string& path, int cube_override) {
  auto recipe = limner::load_recipe(path);
  if (!recipe.ok()) return std::fprintf(stderr, "sample_select_bench: %s\n", recipe.error().message.c_str()), 1;
  if (cube_override > 0)
    for (auto& o : recipe->objects) o.cube_size = cube_override;
  limner::detail::Inputs in;
  if (auto s = limner::detail::load_inputs(*recipe, in); !s.ok())
    return std::fprintf(stderr, "sample_select_bench: %s\n", s.error().message.c_str()), 1;
  const auto& d = in.volume.grid.dims;
  std::printf("\n%s: %lldx%lldx%lld, %zu objects\n", path.c_str(), (long long)d[0], (long long)d[1], (long long)d[2],
              recipe->objects.size());
  double old_total = 0, new_total = 0;
  for (size_t i = 0; i < recipe->objects.size(); ++i) {
    const limner::ObjectSpec& o = recipe->objects[i];
    if (!o.cubes_from_pack.empty() || o.sample.kind == limner::SampleSpec::Kind::box) continue;
    const limner::Volume& sv = o.sample.volume.empty() ? in.volume : in.other_volumes.at(o.sample.volume);
    float lo = in.vmin, hi = in.vmax;
    if (!o.sample.volume.empty()) limner::detail::minmax(sv, lo, hi);
    std::optional<limner::Image> ex;
    if (o.example) ex = *limner::detail::load_example(*o.example, recipe->settings.example_pixels);
    auto t = Clock::now();
    std::vector<uint8_t> region;
    limner::detail::sample_region(*recipe, i, in, sv, region);
    const auto choice = limner::detail::select_sample(*recipe, i, in, sv, lo, hi, ex ? &*ex : nullptr, region);
    const double t_new = since(t);
    const auto& shared = *in.sample_cells.at(o.sample.volume.empty() ? recipe->volume : o.sample.volume);
    t = Clock::now();
    const limner::Box old = old_method(shared.cells.field, region, o.cube_size, ex ? &*ex : nullptr);
    const double t_old = since(t);
    old_total += t_old, new_total += t_new;
    if (!g_png_dir.empty()) write_slice(g_png_dir + "/" + o.name + ".png", shared.cells.field, region, choice.box);
    std::printf("  %-14s C=%-2d  new %-26s d=%.3f inside=%.2f pass %d  %6.3f s (%lld boxes)  |  old %-26s %6.3f s\n",
                o.name.c_str(), o.cube_size, box_text(choice.box).c_str(), choice.distance, choice.inside, choice.pass,
                t_new, (long long)choice.candidates, box_text(old).c_str(), t_old);
  }
  for (const auto& [file, cells] : in.sample_cells)
    std::printf("  feature cells of %s: %lld-voxel cells, %.3f s (in the first object's time)\n", file.c_str(),
                (long long)cells->cells.step, cells->seconds);
  std::printf("  selection summed over objects: new %.3f s, old %.3f s, ratio %.2f\n", new_total, old_total,
              old_total > 0 ? new_total / old_total : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> recipes;
  int cube = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cube") == 0 && i + 1 < argc)
      cube = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--png") == 0 && i + 1 < argc)
      g_png_dir = argv[++i];
    else
      recipes.push_back(argv[i]);
  }
  if (recipes.empty())
    for (const char* r :
         {"/samples/brain/brain.json", "/tests/pipeline/cortex16.json", "/bench/sample_select/engine16.json"})
      recipes.push_back(std::string(LIMNER_SOURCE_DIR) + r);
  int rc = 0;
  for (const auto& r : recipes) rc |= run(r, cube);
  return rc;
}
