// bake_bench: the brain sample (samples/brain/brain.json) baked end to end with 1 and 2 threads;
// per-stage seconds, and the pack's size against the same textures at full volume resolution
// (the paper's 16 C^3 / V^3 comparison) and against the raw volume.
// Usage: bake_bench [RECIPE.json] [--threads 1,2]
#include <tbb/global_control.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "limner/pipeline.h"
#include "limner/recipe.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::string recipe_path = std::string(LIMNER_SOURCE_DIR) + "/samples/brain/brain.json";
  std::vector<int> threads{1, 2};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads.clear();
      for (char* t = std::strtok(argv[++i], ","); t; t = std::strtok(nullptr, ",")) threads.push_back(std::atoi(t));
    } else {
      recipe_path = argv[i];
    }
  }
  auto recipe = limner::load_recipe(recipe_path);
  if (!recipe.ok()) {
    std::fprintf(stderr, "bake_bench: %s\n", recipe.error().message.c_str());
    return 1;
  }
  const fs::path out = fs::temp_directory_path() / ("bake_bench_" + std::to_string(::getpid()) + ".limner");
  std::printf("bake_bench: %s, %zu objects\n", recipe_path.c_str(), recipe->objects.size());
  limner::BakeReport last;
  for (int n : threads) {
    std::error_code ec;
    fs::remove(out, ec);  // a fresh bake: nothing to reuse
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(n));
    limner::BakeOptions o;
    o.out = out.string();
    o.threads = n;
    o.quiet = true;
    auto rep = limner::bake(*recipe, o);
    if (!rep.ok()) {
      std::fprintf(stderr, "bake_bench: %s\n", rep.error().message.c_str());
      return 1;
    }
    std::printf("\nthreads %d\n  %-10s %8s\n", n, "stage", "seconds");
    for (const auto& [stage, s] : rep->stage_seconds) std::printf("  %-10s %8.2f\n", stage.c_str(), s);
    std::printf("  per object (baked in parallel):\n");
    for (const auto& obj : rep->objects)
      std::printf("    %-12s box %3lldx%3lldx%3lld  %6.2f s\n", obj.name.c_str(), (long long)obj.sample.size[0],
                  (long long)obj.sample.size[1], (long long)obj.sample.size[2], obj.seconds);
    double ex = 0, sel = 0, tr = 0, cu = 0;
    for (const auto& obj : rep->objects)
      ex += obj.example_seconds, sel += obj.select_seconds, tr += obj.transfer_seconds, cu += obj.cubes_seconds;
    std::printf("  summed over objects: example %.2f s, sample search %.2f s, colour transfer %.2f s, cubes %.2f s\n",
                ex, sel, tr, cu);
    last = *rep;
  }
  // Rebake with nothing changed: every object's cubes come from the previous pack.
  {
    limner::BakeOptions o;
    o.out = out.string();
    o.force = true;
    o.quiet = true;
    auto rep = limner::bake(*recipe, o);
    if (rep.ok()) std::printf("\nrebake, nothing changed (all reused): %.2f s\n", rep->stage_seconds.back().second);
  }
  std::error_code ec;
  fs::remove(out, ec);
  const double mib = 1024.0 * 1024.0;
  std::printf("\nsizes\n");
  std::printf("  pack file                          %10.2f MiB\n", double(last.pack_bytes) / mib);
  std::printf("  cube textures (atlas, RGBA8)       %10.2f MiB\n", double(last.atlas_bytes) / mib);
  std::printf("  same textures at volume resolution %10.2f MiB  (M x V voxels x RGBA8)\n",
              double(last.full_texture_bytes) / mib);
  std::printf("  raw scalar volume                  %10.2f MiB\n", double(last.volume_bytes) / mib);
  std::printf("  cubes / full-resolution textures   1/%.0f  (paper: 16 C^3 / V^3)\n",
              double(last.full_texture_bytes) / double(last.atlas_bytes));
  std::printf("  pack / raw volume                  %.2f\n", double(last.pack_bytes) / double(last.volume_bytes));
  return 0;
}
