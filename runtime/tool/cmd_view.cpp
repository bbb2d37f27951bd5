// Scaffolding until the view subcommand lands: refuses clearly.
#include <cstdio>

#include "play_common.h"

namespace limner::play {

void register_view(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("view", "(not built yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    std::fprintf(stderr, "limner-play: view: not built yet\n");
    exit_code = 1;
  });
}

}  // namespace limner::play
