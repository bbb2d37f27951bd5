// Scaffolding until the bake subcommand lands: refuses clearly.
#include "cli_common.h"

namespace limner::cli {

void register_bake(CLI::App& app, ExitCode& exit_code) {
  auto* cmd = app.add_subcommand("bake", "(not built yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] { exit_code = fail(make_error(Errc::invalid_argument, "bake: not built yet")); });
}

}  // namespace limner::cli
