// gradients_bench: where the shading gradients should come from, measured three ways on one pack.
//
//   stored:    a GRAD section in the pack (format 1.2 before the derived-gradients bit), uploaded
//              from the mapping;
//   derived:   no GRAD; the renderer derives it at load with one draw per z layer (the bake's
//              packs, SVOL params[1] = 1);
//   in shader: the derived pack rendered with LIMNER_RENDERER_SHADER_GRADIENTS: six more volume
//              fetches at every sample instead of one gradient fetch.
//
// For stored and derived it writes both packs beside each other (the input pack's GRAD or its
// absence decides nothing) and prints the pack bytes, the open to first slice and to first volume
// frame at 512x512 in a fresh process (medians of --runs, warm shader caches) and the renderer's
// creation alone. Slices compute their gradients in the shader either way; the derived pack's
// pass runs before its first volume frame. For all three it prints the median frame time of
// slices and volumes (--frames each, camera or plane moving) at --size.
//
//   gradients_bench PACK [--runs N] [--frames N] [--size S] [--dir DIR]
//   gradients_bench --child PACK | --child-volume PACK (one open; prints seconds)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "limner/limner.h"
#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "renderer_flags.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "gradients_bench: %s\n", why.c_str());
  std::exit(1);
}

// The pack with its gradients `stored` (a GRAD section) or derived, every other section copied.
void write_variant(const limner::PackReader& in, bool stored, const std::string& out) {
  using namespace limner;
  auto volume = read_volume(in);
  if (!volume) fail(volume.error().message);
  PackWriter writer;
  for (const auto& e : in.sections()) {
    if (e.kind == pack::kKindGradients) continue;
    if (e.kind == pack::kKindVolume) {
      SectionShape s;
      s.element_type = e.element_type, s.channels = e.channels, s.rank = e.rank;
      for (int a = 0; a < 3; ++a) s.dims[a] = e.dims[a], s.spacing[a] = e.spacing[a];
      s.value_range[0] = e.value_range[0], s.value_range[1] = e.value_range[1];
      std::copy(std::begin(e.params), std::end(e.params), s.params);
      s.params[pack::kVolumeGradients] = stored ? pack::kGradientsStored : pack::kGradientsDerived;
      if (auto st = writer.add(e.kind, e.id, s, volume->bytes(), pack::Codec(e.codec)); !st) fail(st.error().message);
      continue;
    }
    auto bytes = in.stored_view(e);
    if (!bytes) fail(bytes.error().message);
    if (auto st = writer.add_stored(e, *bytes); !st) fail(st.error().message);
  }
  if (stored) {
    const StoredVolume v{volume->dims,      volume->spacing, volume->element_type, volume->value_min,
                         volume->value_max, volume->bytes(), volume->value_offset};
    const Gradients g = compute_gradients(normalised_values(v), v.dims, v.spacing);
    SectionShape s;
    s.element_type = pack::kElemU8, s.channels = 4, s.rank = 3;
    for (int a = 0; a < 3; ++a) s.dims[a] = v.dims[size_t(a)], s.spacing[a] = v.spacing[size_t(a)];
    s.params[pack::kGradientMaxMilli] = uint32_t(g.max_magnitude * 1000.0f + 0.5f);
    if (auto st = writer.add(pack::kKindGradients, 0, s, std::as_bytes(std::span(g.texels)), pack::kCodecNone); !st)
      fail(st.error().message);
  }
  if (auto st = writer.write_file(out); !st) fail(st.error().message);
}

struct Session {
  limner_headless* headless = nullptr;
  limner_pack* pack = nullptr;
  limner_renderer* renderer = nullptr;
  double create_seconds = 0;
  Session(const std::string& path, int size, uint32_t flags) {
    if (limner_headless_create(size, size, &headless) != LIMNER_OK) fail(limner_last_error());
    if (limner_pack_open(path.c_str(), &pack) != LIMNER_OK) fail(limner_last_error());
    limner_renderer_options options{};
    options.flags = flags;
    const auto t = Clock::now();
    if (limner_renderer_create(pack, &options, &renderer) != LIMNER_OK) fail(limner_last_error());
    std::vector<uint8_t> pixel(size_t(size) * size * 4);
    limner_headless_read_rgba(headless, pixel.data());  // waits for the upload and the pass
    create_seconds = since(t);
  }
  ~Session() {
    limner_renderer_destroy(renderer);
    limner_pack_close(pack);
    limner_headless_destroy(headless);
  }
};

// One fresh process: open, first frame read back; prints the seconds from main's start.
int child(const std::string& path, bool volume) {
  const auto t = Clock::now();
  const int size = 512;
  Session s(path, size, 0);
  limner_set_mode(s.renderer, volume ? LIMNER_MODE_VOLUME : LIMNER_MODE_SLICE);
  std::vector<uint8_t> pixels(size_t(size) * size * 4);
  limner_render(s.renderer, size, size);
  limner_headless_read_rgba(s.headless, pixels.data());
  std::printf("%.4f %.4f\n", since(t), s.create_seconds);
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median whole-process open to first frame, and of the renderer's creation, over `runs`.
std::pair<double, double> open_times(const char* self, const std::string& path, bool volume, int runs) {
  std::vector<double> total, create;
  for (int r = 0; r <= runs; ++r) {  // run 0 primes the shader caches
    std::string command = "'";
    command += self;
    command += volume ? "' --child-volume '" : "' --child '";
    command += path;
    command += "'";
    FILE* p = popen(command.c_str(), "r");
    double a = -1, b = -1;
    if (!p || std::fscanf(p, "%lf %lf", &a, &b) != 2) fail("child failed on " + path);
    pclose(p);
    if (r > 0) total.push_back(a), create.push_back(b);
  }
  return {median(total), median(create)};
}

// Median milliseconds per frame, the plane or the camera moving between frames.
double frame_ms(const std::string& path, limner_mode mode, uint32_t flags, int size, int frames) {
  Session s(path, size, flags);
  limner_set_mode(s.renderer, mode);
  std::vector<uint8_t> pixels(size_t(size) * size * 4);
  std::vector<double> ms;
  for (int f = 0; f <= frames; ++f) {  // frame 0 compiles the program
    if (mode == LIMNER_MODE_SLICE)
      limner_set_plane_axis(s.renderer, 2, 0.3f + 0.4f * float(f) / float(frames));
    else
      limner_set_orbit(s.renderer, 30.0f + 10.0f * float(f), 20.0f, 1.0f);
    const auto t = Clock::now();
    limner_render(s.renderer, size, size);
    limner_headless_read_rgba(s.headless, pixels.data());
    if (f > 0) ms.push_back(1000.0 * since(t));
  }
  return median(ms);
}

}  // namespace

int main(int argc, char** argv) {
  std::string pack, dir = std::filesystem::temp_directory_path().string();
  int runs = 5, frames = 9, size = 512;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) fail(a + " needs a value");
      return std::string(argv[++i]);
    };
    if ((a == "--child" || a == "--child-volume") && i + 1 < argc) return child(argv[i + 1], a == "--child-volume");
    if (a == "--runs")
      runs = std::max(1, std::atoi(next().c_str()));
    else if (a == "--frames")
      frames = std::max(1, std::atoi(next().c_str()));
    else if (a == "--size")
      size = std::max(16, std::atoi(next().c_str()));
    else if (a == "--dir")
      dir = next();
    else if (pack.empty() && a[0] != '-')
      pack = a;
    else
      fail("usage: gradients_bench PACK [--runs N] [--frames N] [--size S] [--dir DIR]");
  }
  if (pack.empty()) fail("usage: gradients_bench PACK [--runs N] [--frames N] [--size S] [--dir DIR]");
  auto reader = limner::PackReader::open(pack);
  if (!reader) fail(pack + ": " + reader.error().message);
  std::string stem = dir;
  stem += "/gradients_bench_";
  stem += std::to_string(::getpid());
  const std::string stored = stem + "_stored.limner", derived = stem + "_derived.limner";
  write_variant(*reader, true, stored);
  write_variant(*reader, false, derived);
  const auto* svol = reader->find(limner::pack::kKindVolume);
  const double voxels = double(svol->dims[0]) * svol->dims[1] * svol->dims[2];
  std::printf("%s: %ux%ux%u voxels, %d runs, %d frames of %dx%d, llvmpipe unless the GL says otherwise\n\n",
              pack.c_str(), svol->dims[0], svol->dims[1], svol->dims[2], runs, frames, size, size);
  std::printf(
      "| gradients | pack MB | bytes / voxel | open to first slice (s) | open to first volume (s) | renderer "
      "creation (s) | slice ms | volume ms |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
  struct Row {
    const char* name;
    const std::string* path;
    uint32_t flags;
    bool opens;
  };
  const Row rows[] = {{"stored (GRAD section)", &stored, 0, true},
                      {"derived at load (GPU pass)", &derived, 0, true},
                      {"in the shader (bench switch)", &derived, LIMNER_RENDERER_SHADER_GRADIENTS, false}};
  for (const Row& r : rows) {
    const double bytes = double(std::filesystem::file_size(*r.path));
    const double slice = frame_ms(*r.path, LIMNER_MODE_SLICE, r.flags, size, frames);
    const double volume = frame_ms(*r.path, LIMNER_MODE_VOLUME, r.flags, size, frames);
    if (r.opens) {
      const auto [open_slice, create] = open_times(argv[0], *r.path, false, runs);
      const double open_volume = open_times(argv[0], *r.path, true, runs).first;
      std::printf("| %s | %.1f | %.2f | %.3f | %.3f | %.3f | %.1f | %.1f |\n", r.name, bytes / 1e6, bytes / voxels,
                  open_slice, open_volume, create, slice, volume);
    } else {
      std::printf("| %s | %.1f | %.2f | as derived | as derived | as derived | %.1f | %.1f |\n", r.name, bytes / 1e6,
                  bytes / voxels, slice, volume);
    }
    std::fflush(stdout);
  }
  std::filesystem::remove(stored);
  std::filesystem::remove(derived);
  return 0;
}
