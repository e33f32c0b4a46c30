// Each module's subcommands are added to the CLI by one function, defined in app/src/cmd_<module>.cpp.
#pragma once

#include <CLI/CLI.hpp>

namespace hullopt::app {

void add_hull_commands(CLI::App& app);
void add_grid_commands(CLI::App& app);
void add_rans_commands(CLI::App& app);
void add_selfprop_commands(CLI::App& app);
void add_zigzag_commands(CLI::App& app);
void add_optimizer_commands(CLI::App& app);
void add_study_commands(CLI::App& app);

// A user error (bad input, bad option): main prints "hullopt: <message>" and exits with 2.
struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace hullopt::app
