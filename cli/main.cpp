// trotlab: command-line lab for quadruped trot control research.
#include <cstdio>
#include <string>
#include <exception>

#include "cli/common.hpp"
#include "analysis/settings_file.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace {
/// An error is one line: line breaks and control characters in a message (a library's
/// multi-line text, a NUL from a file) become spaces.
std::string oneLine(const char* what) {
  std::string s = what;
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  const auto last = s.find_last_not_of(' ');
  return s.substr(0, last == std::string::npos ? 0 : last + 1);
}

/// "trotlab frobnicate": CLI11 would only say that a subcommand is required. Walks the
/// leading words down the subcommand tree and names the first unknown one.
void checkSubcommandNames(CLI::App& app, int argc, char** argv) {
  CLI::App* level = &app;
  std::string path = "trotlab";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return;
    const auto subs = level->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty()) return;
    CLI::App* next = nullptr;
    std::string names;
    for (CLI::App* s : subs) {
      if (s->get_name() == word) next = s;
      names += (names.empty() ? "" : ", ") + s->get_name();
    }
    if (!next) {
      throw trotlab::InputError("'" + path + " " + word + "': unknown command (" + path +
                                " takes one of: " + names + ")");
    }
    level = next;
    path += " " + word;
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trotlab: a lab for convex-MPC trot control of quadrupeds (HyQ, HyQReal, any "
               "URDF quadruped). Outputs are CSV with units in the headers, plus PNG plots."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  app.set_version_flag("--version", trotlab::versionText());
  trotlab::setCommandLine(argc, argv);
  trotlab::cli::addDynamicsCommand(app);
  trotlab::cli::addGaitCommand(app);
  trotlab::cli::addLegInertiaCommand(app);
  trotlab::cli::addRolloutCommand(app);
  trotlab::cli::addReplayCommand(app);
  trotlab::cli::addQpCommand(app);
  trotlab::cli::addRobotCommand(app);
  trotlab::cli::addStudyCommand(app);
  trotlab::cli::addSweepCommand(app);
  trotlab::cli::addTuneCommand(app);
  trotlab::cli::addFootholdsCommand(app);
  try {
    // A command leaves all of its output files or none: they are renamed into place here,
    // after it succeeded (a failure or a signal removes the temporary files).
    trotlab::OutputStaging staging;
    checkSubcommandNames(app, argc, argv);
    app.parse(argc, argv);
    staging.commitAll();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "trotlab: error: %s (see --help)\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const trotlab::InputError& e) {
    std::fprintf(stderr, "trotlab: error: %s\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trotlab: internal error: %s\n", oneLine(e.what()).c_str());
    return 1;
  }
  return 0;
}
