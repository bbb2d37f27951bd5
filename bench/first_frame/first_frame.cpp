// first_frame: the time from opening a pack to its first finished frame, slice and volume, for
// the brain sample and the engine CT, each in a fresh process (a fresh GL context and driver).
//
//   before: the 1.1 path, as the runtime of format 1.1 did it: decode MASK with OpenVDB, then
//           normalise the volume and compute gradients and bricks at load, then upload. Emulated
//           with the baker's decoder and format's makers (the same code the 1.1 runtime ran),
//           into an uncompressed in-memory pack that the current runtime opens.
//   after:  format 1.2: open, decompress, upload.
// Shader compilation counts: "cold" runs disable Mesa's shader cache and Limner's program cache
// (runtime/src/program_cache.h), "Limner only" keeps Limner's, "warm" runs after a priming run
// with both on.
//
//   first_frame [--brain PACK] [--engine PACK] [--runs N]    (engine: render_bench --save-engine-pack)
//   first_frame --child MODE PATH before|after               (one measurement; prints seconds)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "limner/limner.h"
#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "limner/pipeline.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The 1.1 runtime's load work, on a 1.2 pack: MASK through OpenVDB to labels, then the makers.
limner::Result<std::vector<std::byte>> derive_at_load(const std::string& path) {
  using namespace limner;
  auto reader = PackReader::open(path, ReaderOptions{.verify_checksums = true});
  if (!reader) return reader.error();
  PackWriter writer;
  const auto* svol = reader->find(pack::kKindVolume);
  if (!svol) return make_error(Errc::not_found, "no SVOL");
  const std::array<uint32_t, 3> dims{svol->dims[0], svol->dims[1], svol->dims[2]};
  std::vector<uint8_t> labels;
  if (const auto* mask = reader->find(pack::kKindMask)) {
    auto bytes = reader->read(*mask);
    auto table = read_objects(*reader);  // the format's view of OBJS
    if (!bytes || !table) return make_error(Errc::corrupt, "MASK/OBJS");
    const std::vector<MaskObject> objects = mask_objects(table->to_vector());
    auto dense = decode_object_masks(bytes->bytes(), {dims[0], dims[1], dims[2]}, objects);
    if (!dense) return dense.error();
    labels.assign(dense->begin(), dense->end());
  }
  for (const auto& e : reader->sections()) {
    if (e.kind == pack::kKindLabels || e.kind == pack::kKindGradients || e.kind == pack::kKindBricks) continue;
    auto stored = reader->stored_view(e);
    if (!stored) return stored.error();
    if (auto st = writer.add_stored(e, *stored); !st) return st.error();
  }
  auto volume = reader->read(*svol);
  if (!volume) return volume.error();
  const StoredVolume v{dims,
                       {svol->spacing[0], svol->spacing[1], svol->spacing[2]},
                       svol->element_type,
                       svol->value_range[0],
                       svol->value_range[1],
                       volume->bytes()};
  if (auto st = add_gpu_sections(writer, v, labels, pack::kCodecNone, pack::kGradientsStored); !st) return st.error();
  return writer.finish_memory();
}

// One measurement in this process: open (or derive), renderer, one frame of `mode` at 512^2.
int child(const std::string& mode, const std::string& path, bool before) {
  const auto t0 = Clock::now();
  limner_headless* h = nullptr;
  if (limner_headless_create(512, 512, &h) != LIMNER_OK) return 3;
  const double context = since(t0);
  const auto t1 = Clock::now();
  limner_pack* pack = nullptr;
  std::vector<std::byte> memory;
  if (before) {
    auto bytes = derive_at_load(path);
    if (!bytes) {
      std::fprintf(stderr, "first_frame: %s: %s\n", path.c_str(), bytes.error().message.c_str());
      return 1;
    }
    memory = std::move(*bytes);
  }
  const limner_status st =
      before ? limner_pack_open_memory(memory.data(), memory.size(), &pack) : limner_pack_open(path.c_str(), &pack);
  limner_renderer* r = nullptr;
  if (st != LIMNER_OK || limner_renderer_create(pack, nullptr, &r) != LIMNER_OK) {
    std::fprintf(stderr, "first_frame: %s: %s\n", path.c_str(), limner_last_error());
    return 1;
  }
  limner_set_mode(r, mode == "slice" ? LIMNER_MODE_SLICE : LIMNER_MODE_VOLUME);
  std::vector<uint8_t> pixels(512 * 512 * 4);
  limner_render(r, 512, 512);
  limner_headless_read_rgba(h, pixels.data());  // waits for the frame
  std::printf("%.4f %.4f\n", since(t1), context);
  limner_renderer_destroy(r);
  limner_pack_close(pack);
  limner_headless_destroy(h);
  return 0;
}

enum class Caches { cold, limner_only, warm };  // cold: Mesa's and Limner's off; warm: both on

// Runs one child under `caches`; returns its seconds (-1 on failure).
double run_child(const char* self, const std::string& mode, const std::string& path, bool before, Caches caches) {
  const char* env = caches == Caches::cold          ? "MESA_SHADER_CACHE_DISABLE=true LIMNER_PROGRAM_CACHE=off "
                    : caches == Caches::limner_only ? "MESA_SHADER_CACHE_DISABLE=true "
                                                    : "";
  const std::string cmd =
      std::string(env) + "'" + self + "' --child " + mode + " '" + path + "' " + (before ? "before" : "after");
  FILE* p = popen(cmd.c_str(), "r");
  double seconds = -1, context = 0;
  if (p) {
    if (std::fscanf(p, "%lf %lf", &seconds, &context) != 2) seconds = -1;
    pclose(p);
  }
  return seconds;
}

double median_of(const char* self, const std::string& mode, const std::string& path, bool before, Caches caches,
                 int runs) {
  if (caches != Caches::cold) run_child(self, mode, path, before, caches);  // prime the caches
  std::vector<double> v;
  for (int r = 0; r < runs; ++r) v.push_back(run_child(self, mode, path, before, caches));
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string brain = "out/brain.limner", engine;
  int runs = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--child" && i + 3 < argc) return child(argv[i + 1], argv[i + 2], std::string(argv[i + 3]) == "before");
    if (a == "--brain")
      brain = next();
    else if (a == "--engine")
      engine = next();
    else if (a == "--runs")
      runs = std::max(1, std::atoi(next().c_str()));
    else {
      std::fprintf(stderr, "usage: first_frame [--brain PACK] [--engine PACK] [--runs N]\n");
      return 2;
    }
  }
  std::printf(
      "open to first frame, 512x512, fresh process each, median of %d (seconds; targets: slice <= 0.15, volume <= "
      "0.3)\n\n",
      runs);
  std::printf(
      "| pack | mode | before (1.1 path), cold | before, warm | after (1.2), cold | after, Limner's program cache only "
      "| after, warm | warm ratio after/before |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [name, path] : {std::pair<std::string, std::string>{"brain", brain}, {"engine", engine}}) {
    if (path.empty() || access(path.c_str(), R_OK) != 0) {
      std::printf("| %s | (no pack at '%s') | | | | | | |\n", name.c_str(), path.c_str());
      continue;
    }
    for (const std::string mode : {"slice", "volume"}) {
      const double before_cold = median_of(argv[0], mode, path, true, Caches::cold, runs);
      const double before_warm = median_of(argv[0], mode, path, true, Caches::warm, runs);
      const double after_cold = median_of(argv[0], mode, path, false, Caches::cold, runs);
      const double after_limner = median_of(argv[0], mode, path, false, Caches::limner_only, runs);
      const double after_warm = median_of(argv[0], mode, path, false, Caches::warm, runs);
      std::printf("| %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f |\n", name.c_str(), mode.c_str(), before_cold,
                  before_warm, after_cold, after_limner, after_warm, after_warm / before_warm);
      std::fflush(stdout);
    }
  }
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    double load = 0;
    if (std::fscanf(f, "%lf", &load) == 1)
      std::printf("\nload average %.2f (other processes share these cores)\n", load);
    std::fclose(f);
  }
  return 0;
}
