// Shared pieces of the limner-bake subcommands.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "limner/exit_codes.h"
#include "limner/result.h"

namespace limner::cli {

using ExitCode = int;

// Exit codes of limner-bake: the table both tools share (limner/exit_codes.h, README.md).
using limner::kExitFailure;
using limner::kExitOk;
using limner::kExitUsage;

const char* version_string();
// Prints "limner-bake: <message>" on stderr and returns exit_code(error.code).
int fail(const Error& error);

// Each registers its subcommand(s); the callback stores its exit code in `exit_code`.
void register_transfer(CLI::App& app, ExitCode& exit_code);      // transfer          (cmd_transfer.cpp)
void register_cubes(CLI::App& app, ExitCode& exit_code);         // cubes, compose, tile (cmd_cubes.cpp)
void register_bake(CLI::App& app, ExitCode& exit_code);          // bake              (cmd_bake.cpp)
void register_upgrade(CLI::App& app, ExitCode& exit_code);       // upgrade           (cmd_upgrade.cpp)
void register_export_masks(CLI::App& app, ExitCode& exit_code);  // export-masks (cmd_export_masks.cpp)

}  // namespace limner::cli
