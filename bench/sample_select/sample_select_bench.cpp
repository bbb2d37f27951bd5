// sample_select_bench: `sample: auto` on a recipe's objects, the whole-dataset feature search
// against the previous method (the near-largest boxes inside the object's own region, picked by
// luminance mean, sigma and histogram), in the same run. Per object: the chosen box, its feature
// distance, inside fraction and pass, and the seconds of each method; the shared cell build is
// timed apart (the bake does it once per sample volume).
// Usage: sample_select_bench [RECIPE.json ...] [--cube N]   (default: samples/brain/brain.json)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "limner/pipeline.h"
#include "limner/recipe.h"
#include "pipeline/pipeline_internal.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string box_text(const limner::Box& b) {
  if (b.voxel_count() == 0) return "refused";
  char s[64];
  std::snprintf(s, sizeof(s), "%lldx%lldx%lld at (%lld,%lld,%lld)", (long long)b.size[0],
                (long long)b.size[1], (long long)b.size[2], (long long)b.origin[0], (long long)b.origin[1],
                (long long)b.origin[2]);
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

int run(const std::string& path, int cube_override) {
  auto recipe = limner::load_recipe(path);
  if (!recipe.ok())
    return std::fprintf(stderr, "sample_select_bench: %s\n", recipe.error().message.c_str()), 1;
  if (cube_override > 0)
    for (auto& o : recipe->objects) o.cube_size = cube_override;
  limner::detail::Inputs in;
  if (auto s = limner::detail::load_inputs(*recipe, in); !s.ok())
    return std::fprintf(stderr, "sample_select_bench: %s\n", s.error().message.c_str()), 1;
  const auto& d = in.volume.grid.dims;
  std::printf("\n%s: %lldx%lldx%lld, %zu objects\n", path.c_str(), (long long)d[0], (long long)d[1],
              (long long)d[2], recipe->objects.size());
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
    const auto choice = limner::detail::select_sample(*recipe, i, in, sv, lo, hi, ex ? &*ex : nullptr);
    const double t_new = since(t);
    const auto& shared = *in.sample_cells.at(o.sample.volume.empty() ? recipe->volume : o.sample.volume);
    t = Clock::now();
    const auto region = limner::detail::sample_region(*recipe, i, in, sv);
    const limner::Box old = old_method(shared.cells.field, region, o.cube_size, ex ? &*ex : nullptr);
    const double t_old = since(t);
    old_total += t_old, new_total += t_new;
    std::printf(
        "  %-14s C=%-2d  new %-26s d=%.3f inside=%.2f pass %d  %6.3f s (%lld boxes)  |  old %-26s %6.3f s\n",
        o.name.c_str(), o.cube_size, box_text(choice.box).c_str(), choice.distance, choice.inside,
        choice.pass, t_new, (long long)choice.candidates, box_text(old).c_str(), t_old);
  }
  for (const auto& [file, cells] : in.sample_cells)
    std::printf("  feature cells of %s: %lld-voxel cells, %.3f s (in the first object's time)\n",
                file.c_str(), (long long)cells->cells.step, cells->seconds);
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
    else
      recipes.push_back(argv[i]);
  }
  if (recipes.empty()) recipes.push_back(std::string(LIMNER_SOURCE_DIR) + "/samples/brain/brain.json");
  int rc = 0;
  for (const auto& r : recipes) rc |= run(r, cube);
  return rc;
}
