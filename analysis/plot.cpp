#include "analysis/plot.hpp"

#include "core/atomic_file.hpp"
#include "core/data_path.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <system_error>

extern char** environ;

namespace trotlab {

namespace fs = std::filesystem;

fs::path plotsDirectory() {
  if (const char* env = std::getenv("TROTLAB_PLOTS_DIR")) return env;
  return findDataPath("plots");
}

namespace {
// Variables naming files of this run (one path, or several separated by spaces) are
// pointed at where those files can be read now (their staged temporary files).
std::string readablePaths(const std::string& value) {
  std::string out;
  std::size_t start = 0;
  while (start <= value.size()) {
    const std::size_t space = value.find(' ', start);
    const std::string token =
        value.substr(start, space == std::string::npos ? std::string::npos : space - start);
    out += (start ? " " : "") + (token.empty() ? token : findReadablePath(token).string());
    if (space == std::string::npos) break;
    start = space + 1;
  }
  return out;
}
}  // namespace

bool renderPlot(const std::string& script,
                const std::vector<std::pair<std::string, std::string>>& variables,
                const fs::path& png) {
  const fs::path script_path = plotsDirectory() / script;
  AtomicFile file(png);  // an output that cannot be a file fails before gnuplot runs
  // gnuplot writes a temporary PNG in the system's temporary folder (removed on any exit
  // or signal); its bytes then go through the atomic writer like every output.
  static std::atomic<int> counter{0};
  const fs::path tmp = fs::temp_directory_path() /
                       ("trotlab-plot-" + std::to_string(::getpid()) + "-" +
                        std::to_string(counter++) + ".png");
  TempFileGuard guard(tmp);
  // gnuplot's warnings (e.g. an empty range on a flat map) are noise for a valid run: kept
  // aside and shown only if the plot fails.
  fs::path log = tmp;
  log += ".log";
  TempFileGuard log_guard(log);
  std::string expr;
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
    return q + "'";
  };
  for (const auto& [k, v] : variables) expr += k + "=" + quote(readablePaths(v)) + "; ";
  expr += "out=" + quote(tmp.string());
  std::vector<std::string> args{"gnuplot", "-e", expr, script_path.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  std::error_code ec;
  if (rc != 0) {
    std::fprintf(stderr, "trotlab: note: gnuplot not found; no plot %s\n", png.c_str());
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::is_regular_file(tmp, ec)) {
    std::string first_line;
    std::ifstream messages(log);
    std::getline(messages, first_line);
    std::fprintf(stderr, "trotlab: note: gnuplot failed on %s (%s); no plot %s\n",
                 script_path.c_str(), first_line.c_str(), png.c_str());
    return false;
  }
  std::ifstream in(tmp, std::ios::binary);
  file.stream() << in.rdbuf();
  file.commit();
  return true;
}

}  // namespace trotlab
