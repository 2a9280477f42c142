// trotlab: command-line lab for quadruped trot control research.
#include <cstdio>
#include <exception>

#include "cli/common.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"trotlab: a lab for convex-MPC trot control of quadrupeds (HyQ, HyQReal, any "
               "URDF quadruped). Outputs are CSV with units in the headers, plus PNG plots."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  trotlab::cli::addDynamicsCommand(app);
  trotlab::cli::addGaitCommand(app);
  trotlab::cli::addLegInertiaCommand(app);
  trotlab::cli::addRolloutCommand(app);
  trotlab::cli::addStudyCommand(app);
  trotlab::cli::addFootholdsCommand(app);
  try {
    // A command leaves all of its output files or none: they are renamed into place here,
    // after it succeeded (a failure or a signal removes the temporary files).
    trotlab::OutputStaging staging;
    app.parse(argc, argv);
    staging.commitAll();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "trotlab: error: %s (see --help)\n", e.what());
    return 2;
  } catch (const trotlab::InputError& e) {
    std::fprintf(stderr, "trotlab: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trotlab: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
