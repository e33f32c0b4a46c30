// hullopt hull …: import, inspect, export, plot and generate hulls.
#include "hullopt/app/commands.hpp"

namespace hullopt::app {

void add_hull_commands(CLI::App& app) {
  app.add_subcommand("hull", "Import, inspect, export, plot and generate hulls")->require_subcommand(1);
}

}  // namespace hullopt::app
