#include "core/append_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/input_file.hpp"

namespace trotlab {

namespace fs = std::filesystem;

namespace {
/// The log's bytes (bounded: a journal of a sweep, not a data file).
std::string readLog(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return "";
  return readInputFile(path, "log file", std::size_t(1) << 30);
}
}  // namespace

AppendLog::AppendLog(const fs::path& path) : path_(path) {
  const OutputTarget target = findOutputTarget(path);  // refuses directories, sockets, ...
  if (target.kind != OutputTarget::Kind::File) {
    throw InputError(path.string() + ": a log must be a regular file (not a device or FIFO)");
  }
  const std::string text = readLog(target.path);
  const std::size_t complete = text.empty() ? 0 : text.rfind('\n') + 1;  // npos + 1 = 0
  fd_ = ::open(target.path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw OutputError(path.string() + ": cannot open for appending: " + std::strerror(errno));
  }
  if (complete != text.size() && ::ftruncate(fd_, static_cast<off_t>(complete)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw OutputError(path.string() + ": cannot cut its partial last line: " + std::strerror(e));
  }
}

AppendLog::~AppendLog() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendLog::append(const std::string& line) {
  const std::string data = line + "\n";
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(path_.string() + ": write failed: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) {
    throw OutputError(path_.string() + ": fsync failed: " + std::strerror(errno));
  }
}

std::vector<std::string> readLogLines(const fs::path& path) {
  const std::string text = readLog(path);
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // a partial last line is not a line
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace trotlab
