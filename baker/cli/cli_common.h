// Shared pieces of the limner-bake subcommands.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "limner/result.h"

namespace limner::cli {

using ExitCode = int;

// Exit codes of limner-bake.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    // bad input, failed bake
inline constexpr int kExitUsage = 2;      // CLI11 parse errors use this too

const char* version_string();
// Prints "limner-bake: <message>" on stderr and returns kExitFailure.
int fail(const Error& error);

// Each registers its subcommand(s); the callback stores its exit code in `exit_code`.
void register_transfer(CLI::App& app, ExitCode& exit_code);  // transfer          (cmd_transfer.cpp)
void register_cubes(CLI::App& app, ExitCode& exit_code);     // cubes, compose, tile (cmd_cubes.cpp)
void register_bake(CLI::App& app, ExitCode& exit_code);      // bake              (cmd_bake.cpp)
void register_upgrade(CLI::App& app, ExitCode& exit_code);   // upgrade           (cmd_upgrade.cpp)

}  // namespace limner::cli
