#include "analysis/plot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <system_error>

extern char** environ;

namespace trotlab {

namespace fs = std::filesystem;

fs::path plotsDirectory() {
  if (const char* env = std::getenv("TROTLAB_PLOTS_DIR")) return env;
  return TROTLAB_PLOTS_DIR;
}

bool renderPlot(const std::string& script,
                const std::vector<std::pair<std::string, std::string>>& variables,
                const fs::path& png) {
  const fs::path script_path = plotsDirectory() / script;
  fs::path tmp = png;
  tmp += ".tmp." + std::to_string(::getpid());
  std::string expr;
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
    return q + "'";
  };
  for (const auto& [k, v] : variables) expr += k + "=" + quote(v) + "; ";
  expr += "out=" + quote(tmp.string());
  std::vector<std::string> args{"gnuplot", "-e", expr, script_path.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  std::error_code ec;
  if (rc != 0) {
    std::fprintf(stderr, "trotlab: note: gnuplot not found; no plot %s\n", png.c_str());
    return false;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(tmp, ec)) {
    fs::remove(tmp, ec);
    std::fprintf(stderr, "trotlab: note: gnuplot failed on %s; no plot %s\n",
                 script_path.c_str(), png.c_str());
    return false;
  }
  fs::rename(tmp, png, ec);
  return !ec;
}

}  // namespace trotlab
