// limner-play render: headless (EGL) slice or volume images of a pack, written as PNG.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "limner/exit_codes.h"
#include "play_common.h"

namespace limner::play {
namespace {

struct RenderArgs {
  std::string pack;
  std::string size = "512x512";
  int turntable = 0;
  std::string out;
  bool quiet = false;
  SceneOptions scene;
};

int fail_with(limner_status st, const std::string& what) {
  std::fprintf(stderr, "limner-play: render: %s: %s\n", what.c_str(), limner_last_error());
  return st == LIMNER_OK ? kExitFailure : exit_code(Errc(int(st)));
}

std::string frame_path(const std::string& out, int frame) {
  const size_t dot = out.rfind('.');
  const size_t slash = out.rfind('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  char index[16];
  std::snprintf(index, sizeof index, "_%03d", frame);
  return has_ext ? out.substr(0, dot) + index + out.substr(dot) : out + index + ".png";
}

int run(const RenderArgs& a) {
  int width = 0, height = 0;
  char tail = 0;
  if (std::sscanf(a.size.c_str(), "%dx%d%c", &width, &height, &tail) != 2 || width <= 0 || height <= 0 ||
      width > 16384 || height > 16384) {
    std::fprintf(stderr, "limner-play: render: --size needs WxH (1..16384), got '%s'\n", a.size.c_str());
    return kExitUsage;
  }
  const auto t0 = std::chrono::steady_clock::now();
  limner_pack* pack = nullptr;
  if (limner_status st = limner_pack_open(a.pack.c_str(), &pack); st != LIMNER_OK)
    return fail_with(st, "cannot open pack");
  limner_headless* headless = nullptr;
  if (limner_status st = limner_headless_create(width, height, &headless); st != LIMNER_OK) {
    limner_pack_close(pack);
    return fail_with(st, "no headless OpenGL context");
  }
  limner_renderer* renderer = nullptr;
  int code = 0;
  const limner_renderer_options options{};
  if (limner_status st = limner_renderer_create(pack, &options, &renderer); st != LIMNER_OK) {
    code = fail_with(st, "cannot load pack");
  } else {
    float yaw = 0, pitch = 0, distance = 1;
    if (!apply_scene_options(a.scene, pack, renderer, yaw, pitch, distance)) code = kExitUsage;
    limner_mode mode = LIMNER_MODE_VOLUME;
    limner_get_mode(renderer, &mode);
    const char* mode_name = mode == LIMNER_MODE_SLICE ? "slice" : "volume";
    const int frames = a.turntable > 0 ? a.turntable : 1;
    std::vector<uint8_t> pixels(size_t(width) * size_t(height) * 4);
    for (int f = 0; f < frames && code == 0; ++f) {
      if (a.turntable > 0) limner_set_orbit(renderer, yaw + 360.0f * float(f) / float(frames), pitch, distance);
      const std::string path = a.turntable > 0 ? frame_path(a.out, f) : a.out;
      if (limner_status st = limner_render(renderer, width, height); st != LIMNER_OK)
        code = fail_with(st, "render failed");
      else if (limner_status st2 = limner_headless_read_rgba(headless, pixels.data()); st2 != LIMNER_OK)
        code = fail_with(st2, "cannot read pixels");
      else if (limner_status st3 = limner_write_png(path.c_str(), width, height, pixels.data()); st3 != LIMNER_OK)
        code = fail_with(st3, "cannot write image");
      else if (!a.quiet)
        std::printf("wrote %s (%dx%d, %s)\n", path.c_str(), width, height, mode_name);
    }
    if (code == 0 && !a.quiet) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%d frame(s) in %.2f s on %s\n", frames, s, limner_headless_description(headless));
    }
  }
  limner_renderer_destroy(renderer);
  limner_headless_destroy(headless);
  limner_pack_close(pack);
  return code;
}

}  // namespace

void register_render(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "render slice or volume images of a pack headless (EGL), as PNG");
  cmd->add_option("pack", args->pack, "illustration pack (.limner)")->required();
  cmd->add_option("--size", args->size, "WxH pixels (default 512x512)");
  cmd->add_option("--turntable", args->turntable, "N frames around the volume: OUT_000.png ...")
      ->check(CLI::Range(0, 3600));
  cmd->add_option("--out", args->out, "output PNG")->required();
  cmd->add_flag("--quiet", args->quiet, "print nothing on success");
  add_scene_options(*cmd, args->scene);
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace limner::play
