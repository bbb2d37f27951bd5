// Shared pieces of the limner-play subcommands.
#pragma once

#include <CLI/CLI.hpp>

namespace limner::play {

void register_info(CLI::App& app, int& exit_code);    // info, validate (cmd_info.cpp)
void register_render(CLI::App& app, int& exit_code);  // render         (cmd_render.cpp)
void register_view(CLI::App& app, int& exit_code);    // view           (cmd_view.cpp)

}  // namespace limner::play
