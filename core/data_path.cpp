#include "core/data_path.hpp"

#include <unistd.h>

#include <cstdlib>
#include <system_error>

#ifndef TROTLAB_SOURCE_DIR
#error "TROTLAB_SOURCE_DIR must be defined by the build"
#endif

namespace trotlab {

namespace fs = std::filesystem;

namespace {
fs::path locate() {
  if (const char* env = std::getenv("TROTLAB_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path share = exe.parent_path().parent_path() / "share" / "trotlab";
    if (fs::is_directory(share / "models", ec)) return share;
  }
  return TROTLAB_SOURCE_DIR;
}
}  // namespace

const fs::path& findDataRoot() {
  static const fs::path root = locate();  // thread-safe initialisation
  return root;
}

fs::path findDataPath(const std::string& relative) { return findDataRoot() / relative; }

}  // namespace trotlab
