// Scaffolding until the cubes subcommand lands: refuses clearly.
#include "cli_common.h"

namespace limner::cli {

void register_cubes(CLI::App& app, ExitCode& exit_code) {
  auto* cmd = app.add_subcommand("cubes", "(not built yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] { exit_code = fail(make_error(Errc::invalid_argument, "cubes: not built yet")); });
}

}  // namespace limner::cli
