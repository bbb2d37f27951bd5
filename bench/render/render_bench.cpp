// render_bench: the runtime headless on EGL (llvmpipe here). Prints seconds per frame for slice
// and volume mode at each size (sample distance 0.5 voxel, a turning camera or moving plane so
// no frame is reused, glFinish per frame), GPU texture memory by section against one
// full-resolution RGBA8 3D texture per cube set (paper 5.3), the time from opening the pack to
// the first frame, and the VTK 9.1 peers (vtk_peer.py under Xvfb) on the engine CT.
//
//   render_bench [--brain PACK] [--engine NII] [--cubes CUBEPACK] [--frames N] [--peer-frames N]
//                [--sizes 512,1024] [--no-peers] [--gpu] [--save-engine-pack PATH] [--volume-only]
//                [--flags N] [--speedup-sizes 512,...] [--rounds N]
// --speedup-sizes: the speed-up rows (one technique per row) at these sizes (default
// 512; 0: none). --flags: renderer_flags.h bits for every renderer. --volume-only: no slice rows.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "engine_pack.h"
#include "gl.h"
#include "limner/limner.h"
#include "rebrick.h"
#include "renderer_flags.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Args {
  std::string brain = "out/brain.limner";  // scripts/demo bakes it there
  std::string engine = std::string(LIMNER_SHARED_DATA) + "/volumes/engine_ct_256x256x128_u8.nii.gz";
  std::string cubes;
  std::string save_pack;  // also write the engine pack here
  int frames = 10, peer_frames = 5;
  uint32_t brick = 0;  // 0 = the renderer's default
  uint32_t flags = 0;  // LIMNER_RENDERER_* for every renderer
  std::vector<int> sizes{512, 1024};
  std::vector<int> ladder_sizes{512};  // the speed-up rows (--speedup-sizes; empty: none)
  int rounds = 3;
  bool peers = true, gpu = false;
  bool volume_only = false;  // only the volume rows at each size (quick comparisons)
};

bool check(limner_status st, const char* what) {
  if (st == LIMNER_OK) return true;
  std::fprintf(stderr, "render_bench: %s: %s\n", what, limner_last_error());
  return false;
}

struct Row {
  std::string pack, mode;
  int size;
  double seconds;
  double cpu_seconds;  // process CPU time per frame (all llvmpipe threads): less sensitive to other load
};

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

struct Timing {
  double wall, cpu;
};

Timing time_frames(limner_renderer* r, limner_mode mode, int size, int frames) {
  limner_set_mode(r, mode);
  limner_render(r, size, size);  // warm-up at this size (not counted)
  glFinish();
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  for (int f = 0; f < frames; ++f) {
    if (mode == LIMNER_MODE_VOLUME)
      limner_set_orbit(r, 60.0f + 360.0f * float(f + 1) / float(frames + 1), 25.0f, 1.0f);
    else
      limner_set_plane_axis(r, 2, 0.2f + 0.6f * float(f + 1) / float(frames + 1));
    limner_render(r, size, size);
    glFinish();
  }
  return {since(t0) / frames, (cpu_now() - c0) / frames};
}

void print_memory(const std::string& name, const limner_memory_report& m) {
  auto mib = [](uint64_t b) { return double(b) / (1024.0 * 1024.0); };
  std::printf("\nGPU texture memory, %s (MiB):\n", name.c_str());
  std::printf("| volume | gradients | labels | tiling | atlas | objects | opacity | bricks | total |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::printf("| %.2f | %.2f | %.2f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f |\n", mib(m.volume), mib(m.gradients),
              mib(m.labels), mib(m.tiling), mib(m.atlas), mib(m.objects), mib(m.opacity), mib(m.bricks), mib(m.total));
  if (m.full_textures > 0)
    std::printf(
        "cube textures: atlas %.3f MiB + tiling %.3f MiB vs %u full-resolution RGBA8 3D texture(s) %.1f MiB: "
        "atlas = 1/%.0f, atlas + tiling = 1/%.0f\n",
        mib(m.atlas), mib(m.tiling), m.textured_sets, mib(m.full_textures), double(m.full_textures) / double(m.atlas),
        double(m.full_textures) / double(m.atlas + m.tiling));
}

bool bench_pack(const std::string& name, const std::vector<std::byte>* memory, const std::string& path, const Args& a,
                limner_headless* h, std::vector<Row>& rows) {
  limner_headless_resize(h, a.sizes.front(), a.sizes.front());
  const auto t0 = Clock::now();
  limner_pack* pack = nullptr;
  if (!check(memory ? limner_pack_open_memory(memory->data(), memory->size(), &pack)
                    : limner_pack_open(path.c_str(), &pack),
             "open"))
    return false;
  limner_renderer* r = nullptr;
  limner_renderer_options options{};
  options.brick_size = a.brick;
  options.flags = a.flags;
  if (!check(limner_renderer_create(pack, &options, &r), "renderer")) {
    limner_pack_close(pack);
    return false;
  }
  limner_set_mode(r, LIMNER_MODE_VOLUME);
  limner_render(r, a.sizes.front(), a.sizes.front());
  glFinish();
  const double first = since(t0);
  limner_volume_info vi{};
  limner_pack_volume_info(pack, &vi);
  std::printf("\n== %s: %ux%ux%u, %u objects; open to first frame (volume %dx%d): %.2f s\n", name.c_str(), vi.dims[0],
              vi.dims[1], vi.dims[2], limner_pack_object_count(pack), a.sizes.front(), a.sizes.front(), first);
  limner_memory_report m{};
  limner_renderer_memory(r, &m);
  print_memory(name, m);
  for (int size : a.sizes) {
    if (!check(limner_headless_resize(h, size, size), "resize")) break;
    if (!a.volume_only) {
      const Timing slice = time_frames(r, LIMNER_MODE_SLICE, size, a.frames * 3);
      rows.push_back({name, "slice", size, slice.wall, slice.cpu});
    }
    const Timing volume = time_frames(r, LIMNER_MODE_VOLUME, size, a.frames);
    rows.push_back({name, "volume", size, volume.wall, volume.cpu});
    std::fflush(stdout);
  }
  if (a.volume_only) {
    limner_renderer_destroy(r);
    limner_pack_close(pack);
    return true;
  }
  // What the accelerations buy: the first object hidden, then no empty-space skipping.
  const int s0 = a.sizes.front();
  limner_headless_resize(h, s0, s0);
  limner_object_params p{};
  if (limner_renderer_object_count(r) > 1 && limner_get_object_params(r, 0, &p) == LIMNER_OK) {
    p.visible = 0;
    limner_set_object_params(r, 0, &p);
    char label[96];
    std::snprintf(label, sizeof label, "volume, '%s' hidden", [&] {
      static limner_object_info info;
      limner_pack_object_info(pack, 0, &info);
      return info.name;
    }());
    const Timing t = time_frames(r, LIMNER_MODE_VOLUME, s0, a.frames);
    rows.push_back({name, label, s0, t.wall, t.cpu});
  }
  limner_renderer_destroy(r);
  limner_renderer_options full = options;
  full.flags = LIMNER_RENDERER_NO_EMPTY_SPACE_SKIPPING;
  if (check(limner_renderer_create(pack, &full, &r), "renderer")) {
    const Timing t = time_frames(r, LIMNER_MODE_VOLUME, s0, 2);
    rows.push_back({name, "volume, no empty-space skipping", s0, t.wall, t.cpu});
    limner_renderer_destroy(r);
  }
  limner_pack_close(pack);
  return true;
}

// The ray march's speed-ups one at a time, each row adding one to the row above, on the same pack:
// the ratios to the row above and to the first row. Every renderer renders in turn for `rounds`
// rounds (the same turning camera) and each keeps its fastest round, so a load change on these
// shared cores hits all rows alike.
struct Step {
  const char* what;
  uint32_t brick;  // the pack's BRCK remade at this size
  uint32_t flags;
};

void bench_speedups(const std::string& name, std::span<const std::byte> pack_bytes, const Args& a, limner_headless* h) {
  const uint32_t all = LIMNER_RENDERER_FIXED_STEP | LIMNER_RENDERER_NO_JITTER | LIMNER_RENDERER_NO_LOOKUP_CACHE;
  const Step steps[] = {
      {"none (8-voxel bricks, fixed step, no jitter, cube index per sample)", 8, all},
      {"+ 4-voxel bricks", 4, all},
      {"+ cube index once per tiling cell", 4, all & ~LIMNER_RENDERER_NO_LOOKUP_CACHE},
      {"+ adaptive step", 4, LIMNER_RENDERER_NO_JITTER},
      {"+ jittered start (all, as shipped)", 4, 0},
  };
  const int n = int(std::size(steps));
  std::vector<std::vector<std::byte>> packs;
  std::vector<limner_pack*> opened(n, nullptr);
  std::vector<limner_renderer*> renderers(n, nullptr);
  std::map<uint32_t, size_t> by_brick;
  for (int i = 0; i < n; ++i) {
    if (!by_brick.count(steps[i].brick)) {
      auto remade = limner::bench::with_brick_size(pack_bytes, steps[i].brick);
      if (!remade) {
        std::printf("speed-ups, %s: %s\n", name.c_str(), remade.error().message.c_str());
        return;
      }
      by_brick[steps[i].brick] = packs.size();
      packs.push_back(std::move(*remade));
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto& bytes = packs[by_brick[steps[i].brick]];
    limner_renderer_options o{};
    o.flags = steps[i].flags | a.flags;
    if (!check(limner_pack_open_memory(bytes.data(), bytes.size(), &opened[i]), "open") ||
        !check(limner_renderer_create(opened[i], &o, &renderers[i]), "renderer"))
      return;
  }
  for (int size : a.ladder_sizes) {
    if (!check(limner_headless_resize(h, size, size), "resize")) break;
    std::vector<Timing> best(n, Timing{1e9, 1e9});
    for (int round = 0; round < a.rounds; ++round)
      for (int i = 0; i < n; ++i) {
        const Timing t = time_frames(renderers[i], LIMNER_MODE_VOLUME, size, a.frames);
        best[i] = {std::min(best[i].wall, t.wall), std::min(best[i].cpu, t.cpu)};
      }
    double load = 0;
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
      if (std::fscanf(f, "%lf", &load) != 1) load = -1;
      std::fclose(f);
    }
    std::printf("\nspeed-ups, %s, volume %dx%d (fastest of %d rounds of %d frames; load average %.2f):\n", name.c_str(),
                size, size, a.rounds, a.frames, load);
    std::printf(
        "| step | s/frame | CPU s/frame | / row above, wall (CPU) | / first row, wall (CPU) |\n"
        "|---|---:|---:|---:|---:|\n");
    for (int i = 0; i < n; ++i) {
      const Timing& above = best[i > 0 ? i - 1 : 0];
      std::printf("| %s | %.4f | %.4f | %.2f (%.2f) | %.2f (%.2f) |\n", steps[i].what, best[i].wall, best[i].cpu,
                  best[i].wall / above.wall, best[i].cpu / above.cpu, best[i].wall / best[0].wall,
                  best[i].cpu / best[0].cpu);
    }
    std::fflush(stdout);
  }
  for (int i = 0; i < n; ++i) {
    limner_renderer_destroy(renderers[i]);
    limner_pack_close(opened[i]);
  }
}

struct PeerTiming {
  double wall = 0, cpu = 0;
};

std::map<std::string, PeerTiming> run_peers(const Args& a) {
  std::map<std::string, PeerTiming> out;
  std::string sizes;
  for (int s : a.sizes) {
    if (!sizes.empty()) sizes.push_back(',');
    sizes.append(std::to_string(s));
  }
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x1280x24 -noreset' /usr/bin/python3 " LIMNER_BENCH_DIR
                          "/vtk_peer.py --volume '" +
                          a.engine + "' --sizes " + sizes + " --frames " + std::to_string(a.peer_frames) +
                          " --sample-distance 0.5 --ramp 80,255,0.5 2>/dev/null";
  std::printf("\npeers: %s\n", cmd.c_str());
  std::fflush(stdout);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[256];
  while (std::fgets(line, sizeof line, p)) {
    char mapper[32];
    int size;
    double wall, cpu;
    if (std::sscanf(line, "peer %31s %d %lf %lf", mapper, &size, &wall, &cpu) == 4) {
      std::string key = mapper;
      key.push_back(':');
      key.append(std::to_string(size));
      out[key] = {wall, cpu};
    }
  }
  const int rc = pclose(p);
  if (rc != 0 || out.empty()) std::printf("peers: VTK run failed or printed nothing (needs python3-vtk9 and xvfb)\n");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (arg == "--brain")
      a.brain = next();
    else if (arg == "--engine")
      a.engine = next();
    else if (arg == "--cubes")
      a.cubes = next();
    else if (arg == "--save-engine-pack")
      a.save_pack = next();
    else if (arg == "--frames")
      a.frames = std::max(1, std::atoi(next().c_str()));
    else if (arg == "--peer-frames")
      a.peer_frames = std::max(1, std::atoi(next().c_str()));
    else if (arg == "--no-peers")
      a.peers = false;
    else if (arg == "--volume-only")
      a.volume_only = true;
    else if (arg == "--flags")
      a.flags = uint32_t(std::strtoul(next().c_str(), nullptr, 0));
    else if (arg == "--brick")
      a.brick = uint32_t(std::max(0, std::atoi(next().c_str())));
    else if (arg == "--gpu")
      a.gpu = true;
    else if (arg == "--sizes") {
      a.sizes.clear();
      std::stringstream ss(next());
      std::string item;
      while (std::getline(ss, item, ',')) a.sizes.push_back(std::atoi(item.c_str()));
    } else if (arg == "--speedup-sizes") {
      a.ladder_sizes.clear();
      std::stringstream ss(next());
      std::string item;
      while (std::getline(ss, item, ','))
        if (std::atoi(item.c_str()) > 0) a.ladder_sizes.push_back(std::atoi(item.c_str()));
    } else if (arg == "--rounds") {
      a.rounds = std::max(1, std::atoi(next().c_str()));
    } else {
      std::fprintf(stderr,
                   "usage: render_bench [--brain PACK] [--engine NII] [--cubes PACK] [--frames N] "
                   "[--peer-frames N] [--sizes 512,1024] [--no-peers] [--gpu] [--save-engine-pack PATH]\n"
                   "       [--volume-only] [--flags N] [--speedup-sizes 512,...] [--rounds N]\n");
      return 2;
    }
  }
  if (a.gpu) {
    setenv("LIMNER_EGL_PLATFORM", "device", 1);  // a GPU's EGL device rather than Mesa's surfaceless llvmpipe
    unsetenv("LIBGL_ALWAYS_SOFTWARE");
    a.frames = std::max(a.frames, 60);
    a.peers = false;
  }
  const auto tc = Clock::now();
  limner_headless* h = nullptr;
  if (!check(limner_headless_create(a.sizes.front(), a.sizes.front(), &h), "headless context")) return 1;
  const std::string device = limner_headless_description(h);
  std::printf("render_bench on %s (context in %.2f s), sample distance 0.5 voxel, %d frames per volume row\n",
              device.c_str(), since(tc), a.frames);

  std::vector<Row> rows;
  FILE* brain = std::fopen(a.brain.c_str(), "rb");
  if (brain) {
    std::vector<std::byte> bytes;
    std::byte buf[1 << 16];
    for (size_t got; (got = std::fread(buf, 1, sizeof buf, brain)) > 0;) bytes.insert(bytes.end(), buf, buf + got);
    std::fclose(brain);
    bench_pack("brain", nullptr, a.brain, a, h, rows);
    if (!a.ladder_sizes.empty()) bench_speedups("brain", bytes, a, h);
  } else {
    std::printf(
        "\n== brain: %s not found (make it with scripts/demo or limner-bake bake samples/brain/brain.json --out "
        "out/brain.limner; or --brain PACK)\n",
        a.brain.c_str());
  }
  limner::bench::EnginePackOptions eo;
  eo.volume_path = a.engine;
  eo.cube_pack = a.cubes;
  auto engine = limner::bench::make_engine_pack(eo);
  if (engine && !a.save_pack.empty()) {
    FILE* f = std::fopen(a.save_pack.c_str(), "wb");
    if (!f || std::fwrite(engine->data(), 1, engine->size(), f) != engine->size())
      std::printf("cannot write %s\n", a.save_pack.c_str());
    if (f) std::fclose(f);
  }
  if (!engine)
    std::printf("\n== engine: %s\n", engine.error().message.c_str());
  else {
    bench_pack("engine", &*engine, "", a, h, rows);
    if (!a.ladder_sizes.empty()) bench_speedups("engine", *engine, a, h);
  }
  limner_headless_destroy(h);

  std::map<std::string, PeerTiming> peers;
  if (a.peers && engine) peers = run_peers(a);

  double load[3] = {0, 0, 0};
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  std::printf("\nload average %.2f (other processes share these cores: wall times are upper bounds)\n", load[0]);
  std::printf(
      "\n| pack | mode | size | s/frame | fps | CPU s/frame | / VTK GPU | / VTK fixed-point |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    std::string vs_gpu = "", vs_fixed = "";
    if (r.pack == "engine" && r.mode == "volume") {
      char buf[32];
      const std::string size = std::to_string(r.size);
      std::string gpu_key = "gpu:", fixed_key = "fixed:";
      gpu_key.append(size);
      fixed_key.append(size);
      // Ratios of wall time (and of CPU time in brackets): below 1 means we are faster.
      if (peers.count(gpu_key))
        std::snprintf(buf, sizeof buf, "%.2f (%.2f)", r.seconds / peers[gpu_key].wall,
                      r.cpu_seconds / peers[gpu_key].cpu),
            vs_gpu = buf;
      if (peers.count(fixed_key))
        std::snprintf(buf, sizeof buf, "%.2f (%.2f)", r.seconds / peers[fixed_key].wall,
                      r.cpu_seconds / peers[fixed_key].cpu),
            vs_fixed = buf;
    }
    std::printf("| %s | %s | %dx%d | %.4f | %.1f | %.4f | %s | %s |\n", r.pack.c_str(), r.mode.c_str(), r.size, r.size,
                r.seconds, 1.0 / r.seconds, r.cpu_seconds, vs_gpu.c_str(), vs_fixed.c_str());
  }
  for (const auto& [key, s] : peers) {
    const std::string mapper = key.substr(0, key.find(':')), size = key.substr(key.find(':') + 1);
    std::printf("| engine | VTK %s volume | %sx%s | %.4f | %.1f | %.4f | | |\n",
                mapper == "gpu" ? "GPU ray cast" : "fixed-point CPU", size.c_str(), size.c_str(), s.wall, 1.0 / s.wall,
                s.cpu);
  }
  if (a.gpu)
    std::printf(
        "\ntargets (GPU): volume >= 120 fps at 1024x1024, slice >= 500 fps%s\n",
        device.find("llvmpipe") != std::string::npos ? "; NOT MET HERE: --gpu found no GPU, this ran on llvmpipe" : "");
  else
    std::printf(
        "\ntargets (llvmpipe): engine volume / VTK fixed-point <= 0.6 at 512 and 1024; brain volume "
        "<= 0.6 x the speed-up rows' first row; slice >= 60 fps at 1024x1024\n");
  return 0;
}
