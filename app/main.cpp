// breach: damaged-ship hydrodynamics. This file only parses the command line and dispatches;
// the work is in the libraries (core, meshtool, ...), called from the subcommands in app/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "breach/core/error.h"
#include "commands.h"

int main(int argc, char** argv) {
  using namespace breach;
  CLI::App app{"breach " BREACH_VERSION
               " - hydrodynamics of damaged ships (hull meshes, hydrostatics, GZ, damage, BEM, roll decay; time to capsize "
               "in progress)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "breach " BREACH_VERSION);
  app::Runner run;
  app::AddRunCommand(app, &run);
  app::AddMeshCommands(app, &run);
  app::AddStabilityCommands(app, &run);
  app::AddHrmCommand(app, &run);
  app::AddBemCommand(app, &run);
  app::AddDecayCommands(app, &run);
  app::AddDatabaseCommands(app, &run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "breach: " << e.what() << " (see 'breach --help')\n";
    return app::kExitInputError;
  }
  try {
    return run ? run() : app::kExitOk;
  } catch (const core::InputError& e) {
    std::cerr << "breach: error: " << e.what() << "\n";
    return app::kExitInputError;
  } catch (const core::NumericalError& e) {
    std::cerr << "breach: numerical failure: " << e.what() << "\n";
    return app::kExitNumericalError;
  } catch (const std::bad_alloc&) {
    std::cerr << "breach: out of memory\n";
    return app::kExitNumericalError;
  } catch (const std::exception& e) {
    std::cerr << "breach: internal error: " << e.what() << "\n";
    return app::kExitInternal;
  }
}
