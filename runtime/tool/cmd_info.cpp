// Scaffolding until the info subcommand lands: refuses clearly.
#include <cstdio>

#include "play_common.h"

namespace limner::play {

void register_info(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("info", "(not built yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    std::fprintf(stderr, "limner-play: info: not built yet\n");
    exit_code = 1;
  });
}

}  // namespace limner::play
