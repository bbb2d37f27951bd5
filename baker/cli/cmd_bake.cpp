// limner-bake bake RECIPE.json --out PACK.limner [--threads N] [--force] [--reuse OLD.limner] [--max-dim N]
#include <tbb/global_control.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "limner/pipeline.h"
#include "limner/recipe.h"

namespace limner::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

struct BakeArgs {
  std::string recipe, out, reuse;
  int threads = 0, max_dim = 0;
  bool force = false, check_only = false, quiet = false;
};

int run_bake(const BakeArgs& a) {
  auto recipe = load_recipe(a.recipe);
  if (!recipe.ok()) return fail(recipe.error());
  if (a.check_only) {
    std::printf("%s: recipe is valid (%zu objects)\n", a.recipe.c_str(), recipe->objects.size());
    return kExitOk;
  }
  std::unique_ptr<tbb::global_control> limit;
  if (a.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(a.threads));
  BakeOptions options;
  options.out = a.out;
  options.reuse = a.reuse;
  options.force = a.force;
  options.threads = a.threads;
  options.max_dim = a.max_dim;
  options.quiet = a.quiet;
  options.cancel = &g_interrupted;
  auto previous = std::signal(SIGINT, on_sigint);
  auto report = bake(*recipe, options);
  std::signal(SIGINT, previous);
  if (!report.ok()) {
    return fail(report.error());  // cancelled: 130
  }
  if (report->level != std::array<int64_t, 3>{1, 1, 1} && !a.quiet)
    std::fprintf(stderr, "bake: a smaller level: %lldx%lldx%lld voxels, the scan's downsampled %lldx%lldx%lld\n",
                 (long long)report->dims[0], (long long)report->dims[1], (long long)report->dims[2],
                 (long long)report->level[0], (long long)report->level[1], (long long)report->level[2]);
  int baked = 0, reused = 0, borrowed = 0;
  for (const auto& o : report->objects) {
    baked += o.source == "baked", reused += o.source == "reused", borrowed += o.source == "cubes_from";
    if (!a.quiet)
      std::fprintf(
          stderr,
          "bake:   %-16s %-10s %-8s %6.2f s (example %.2f, sample %.2f, transfer %.2f, solid %.2f, cubes %.2f)\n",
          o.name.c_str(), o.source.c_str(), o.texture_source.empty() ? "-" : o.texture_source.c_str(), o.seconds,
          o.example_seconds, o.select_seconds, o.transfer_seconds, o.solid_seconds, o.cubes_seconds);
  }
  std::printf("%s: %zu objects (%d baked, %d reused, %d from texture packs), %.1f MiB, %.1f s\n", a.out.c_str(),
              report->objects.size(), baked, reused, borrowed, double(report->pack_bytes) / (1024.0 * 1024.0),
              report->stage_seconds.empty() ? 0.0 : report->stage_seconds.back().second);
  return kExitOk;
}

}  // namespace

void register_bake(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<BakeArgs>();
  auto* cmd = app.add_subcommand("bake", "Bake a recipe (JSON) into one illustration pack");
  // No CLI::ExistingFile: a missing recipe is bad input (exit 1, one line), not a usage error.
  cmd->add_option("recipe", args->recipe, "Recipe JSON file (see docs/pipeline.md)")->required();
  cmd->add_option("--out,-o", args->out, "Output pack (.limner); refused if it exists, unless --force");
  cmd->add_option("--threads,-j", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--max-dim", args->max_dim,
                  "A smaller level: the scan and labels downsampled by whole factors until no axis exceeds N voxels "
                  "(for browsers and machines with smaller 3D textures)")
      ->check(CLI::Range(16, 65535));
  cmd->add_flag("--force,-f", args->force, "Overwrite the output pack");
  cmd->add_option("--reuse", args->reuse,
                  "Reuse unchanged objects' cubes from this pack (default: the existing --out pack)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--check", args->check_only, "Only validate the recipe");
  cmd->add_flag("--quiet,-q", args->quiet, "No per-stage lines");
  cmd->callback([args, &exit_code] {
    if (!args->check_only && args->out.empty()) {
      exit_code = fail(make_error(Errc::invalid_argument, "bake: --out PACK.limner is required"));
      return;
    }
    exit_code = run_bake(*args);
  });
}

}  // namespace limner::cli
