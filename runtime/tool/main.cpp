// limner-play: the player tool. Each subcommand lives in its own cmd_*.cpp.
#include <CLI/CLI.hpp>

#include "limner/exit_codes.h"
#include "play_common.h"

int main(int argc, char** argv) {
  CLI::App app{"limner-play: views, renders, inspects and validates Limner illustration packs"};
  app.set_version_flag("--version", "limner-play " LIMNER_VERSION_STRING);
  app.require_subcommand(1);
  int exit_code = 0;
  limner::play::register_info(app, exit_code);
  limner::play::register_render(app, exit_code);
  limner::play::register_view(app, exit_code);
  limner::play::register_views(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : limner::kExitUsage;  // --help, --version: 0; CLI11's own codes are 100+
  }
  return exit_code;
}
