// Subcommand registry of the cagex command line. A cmd_NAME.cpp file defines
//   static void setup(CLI::App& app) { auto* sub = app.add_subcommand(...); ... }
//   static const bool registered = cagex::cli::register_command(100, &setup);
// and the command is there; main.cpp needs no change. Callbacks throw
// cagex::Error (or CLI::Error) on failure; main turns that into one line on
// stderr and a non-zero exit code.
#pragma once

#include <CLI/CLI.hpp>

#include "cagex/mesh/error.h"

namespace cagex::cli {

using SetupFunction = void (*)(CLI::App& app);

// The exit code of an error of this kind (main.cpp documents the scheme).
int exit_code(ErrorKind kind);

// A command that finished but must report a partial failure (cagex study:
// some configurations failed, their results written) sets the exit code main
// returns instead of 0.
void set_exit_code(int code);
int exit_code_set();

// order sorts the subcommands in --help (smaller first).
bool register_command(int order, SetupFunction setup);
void setup_all_commands(CLI::App& app);

}  // namespace cagex::cli
