#pragma once
// An append-only log of complete lines: each append() writes one whole line and fsyncs it,
// so that after a crash or SIGKILL the file holds every line appended before, each
// complete, plus at most one partial last line, which reading drops (and opening cuts off).
#include <filesystem>
#include <string>
#include <vector>

namespace trotlab {

class AppendLog {
 public:
  /// Opens (creating) `path` for appending. InputError if it exists and is not a regular
  /// file (after symlinks); a partial last line left by a crash is cut off first.
  explicit AppendLog(const std::filesystem::path& path);
  ~AppendLog();
  AppendLog(const AppendLog&) = delete;
  AppendLog& operator=(const AppendLog&) = delete;
  /// Appends `line` and a newline in one write, then fsyncs. OutputError on failure.
  void append(const std::string& line);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// The complete lines of a log (a partial last line is not returned); empty if absent.
std::vector<std::string> readLogLines(const std::filesystem::path& path);

}  // namespace trotlab
