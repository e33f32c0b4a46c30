// hullopt: the command line over the hullopt libraries.
#include <cstdio>
#include <exception>
#include <iostream>

#include "hullopt/app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hullopt — CFD-based multi-objective hull-form optimization"};
  app.set_version_flag("--version", std::string("hullopt ") + HULLOPT_VERSION);
  app.require_subcommand(1);

  hullopt::app::add_hull_commands(app);
#if defined(HULLOPT_HAVE_GRIDGEN)
  hullopt::app::add_grid_commands(app);
#endif
#if defined(HULLOPT_HAVE_RANS)
  hullopt::app::add_rans_commands(app);
#endif
#if defined(HULLOPT_HAVE_SELFPROP)
  hullopt::app::add_selfprop_commands(app);
#endif
#if defined(HULLOPT_HAVE_ZIGZAG)
  hullopt::app::add_zigzag_commands(app);
#endif
#if defined(HULLOPT_HAVE_OPTIMIZER)
  hullopt::app::add_optimizer_commands(app);
#endif
#if defined(HULLOPT_HAVE_STUDY)
  hullopt::app::add_study_commands(app);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hullopt::app::UserError& e) {
    std::fflush(stdout);
    std::cerr << "hullopt: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "hullopt: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
