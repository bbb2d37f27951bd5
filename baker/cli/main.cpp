// limner-bake: the authoring tool. Each subcommand lives in its own cmd_*.cpp.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "cli_common.h"

int main(int argc, char** argv) {
  CLI::App app{"limner-bake: bakes illustrative 3D textures and illustration packs"};
  app.set_version_flag("--version", limner::cli::version_string());
  app.require_subcommand(1);
  limner::cli::ExitCode exit_code = 0;
  limner::cli::register_transfer(app, exit_code);
  limner::cli::register_cubes(app, exit_code);
  limner::cli::register_bake(app, exit_code);
  limner::cli::register_upgrade(app, exit_code);
  limner::cli::register_export_masks(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other parse error is a usage error (docs/pipeline.md).
    const int code = app.exit(e);
    return code == 0 ? 0 : limner::cli::kExitUsage;
  }
  return exit_code;
}
