#include "core/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>
#include <mutex>
#include <system_error>
#include <vector>

namespace trotlab {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------
// Temporary files removed on SIGINT/SIGTERM/SIGHUP. The handler may only make
// async-signal-safe calls, so registered paths live in fixed slots of a list that is only
// ever prepended to (never freed): the handler walks it and unlinks the active slots.
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 active
  char path[PATH_MAX];
  Slot* next = nullptr;
};
std::atomic<Slot*> g_slots{nullptr};
std::once_flag g_handlers_installed;

void removeTempFilesAndReraise(int sig) {
  for (Slot* s = g_slots.load(); s != nullptr; s = s->next) {
    if (s->state.load() == 2) ::unlink(s->path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void installHandlers() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = removeTempFilesAndReraise;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

Slot* registerTempPath(const fs::path& p) {
  std::call_once(g_handlers_installed, installHandlers);
  const std::string s = p.string();
  if (s.size() >= PATH_MAX) throw InputError("output path too long: '" + s + "'");
  for (Slot* slot = g_slots.load(); slot != nullptr; slot = slot->next) {
    int expected = 0;
    if (slot->state.compare_exchange_strong(expected, 1)) {
      std::memcpy(slot->path, s.c_str(), s.size() + 1);
      slot->state.store(2);
      return slot;
    }
  }
  auto* slot = new Slot;  // never freed: the signal handler may walk the list at any time
  std::memcpy(slot->path, s.c_str(), s.size() + 1);
  slot->state.store(2);
  Slot* head = g_slots.load();
  do {
    slot->next = head;
  } while (!g_slots.compare_exchange_weak(head, slot));
  return slot;
}

// ---------------------------------------------------------------------------------------
testing::WriteFunction g_write = nullptr;

std::string errnoText(int e) { return std::error_code(e, std::generic_category()).message(); }

/// Writes all of `data` to `fd`; OutputError naming `what` on failure or a write of 0.
void writeAll(int fd, const std::string& data, const fs::path& what) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = g_write ? g_write(fd, p, left) : ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = (n < 0) ? errno : EIO;
      throw OutputError("cannot write '" + what.string() + "': " + errnoText(e));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

fs::path tempPathFor(const fs::path& final_path) {
  fs::path t = final_path;
  t += ".tmp." + std::to_string(::getpid());
  return t;
}

/// Writes `data` into a new temporary file beside `final_path` and fsyncs it. The returned
/// guard removes the file unless released.
std::unique_ptr<TempFileGuard> writeTempFile(const fs::path& final_path, const std::string& data) {
  const fs::path temp = tempPathFor(final_path);
  ::unlink(temp.c_str());  // our own pid's leftover (a failed earlier attempt), if any
  auto guard = std::make_unique<TempFileGuard>(temp);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw OutputError("cannot create '" + temp.string() + "' for '" + final_path.string() +
                      "': " + errnoText(errno));
  }
  try {
    writeAll(fd, data, final_path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw OutputError("cannot write '" + final_path.string() + "' (fsync): " + errnoText(e));
  }
  if (::close(fd) != 0) {
    throw OutputError("cannot write '" + final_path.string() + "' (close): " +
                      errnoText(errno));
  }
  return guard;
}

void renameOnto(TempFileGuard& temp, const fs::path& final_path) {
  if (::rename(temp.path().c_str(), final_path.c_str()) != 0) {
    throw OutputError("cannot rename onto '" + final_path.string() + "': " + errnoText(errno));
  }
  temp.release();
}

/// Writes `data` into an existing character device or FIFO.
void writeInPlace(const fs::path& path, const std::string& data) {
  // O_NONBLOCK: a FIFO nobody reads fails at once (ENXIO) instead of blocking forever.
  const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    if (e == ENXIO) throw OutputError("cannot write '" + path.string() + "': a FIFO nobody reads");
    throw OutputError("cannot write '" + path.string() + "': " + errnoText(e));
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  try {
    writeAll(fd, data, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) {
    throw OutputError("cannot write '" + path.string() + "' (close): " + errnoText(errno));
  }
}

// ---------------------------------------------------------------------------------------
struct Staged {
  fs::path given_path;  // as the caller named it
  fs::path final_path;
  std::unique_ptr<TempFileGuard> temp;  // File targets
  std::string data;                     // Stream targets, written at commitAll()
  bool in_place = false;
};
std::mutex g_staging_mutex;
std::vector<Staged>* g_staged = nullptr;  // non-null while an OutputStaging is alive

}  // namespace

// -----------------------------------------------------------------------------------------
OutputTarget findOutputTarget(const fs::path& path) {
  if (path.empty()) throw InputError("empty output path");
  fs::path p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT) {
        throw InputError("cannot write '" + path.string() + "': " + errnoText(errno));
      }
      const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
      std::error_code ec;
      if (!fs::is_directory(parent, ec)) {
        throw InputError("cannot write '" + path.string() + "': its folder '" +
                         parent.string() + "' does not exist");
      }
      return {OutputTarget::Kind::File, p};
    }
    if (S_ISLNK(st.st_mode)) {
      if (hops >= 40) throw InputError("cannot write '" + path.string() + "': symlink loop");
      std::error_code ec;
      const fs::path link = fs::read_symlink(p, ec);
      if (ec) throw InputError("cannot write '" + path.string() + "': " + ec.message());
      p = link.is_absolute() ? link : p.parent_path() / link;
      continue;
    }
    if (S_ISREG(st.st_mode)) return {OutputTarget::Kind::File, p};
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return {OutputTarget::Kind::Stream, p};
    const char* what = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw InputError("cannot write output file '" + path.string() + "': " +
                     (p == path ? "it" : "'" + p.string() + "'") + " is " + what +
                     " (a regular file, a new name, a character device or a FIFO is allowed)");
  }
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  resolved_ = findOutputTarget(target_);
  if (resolved_.kind == OutputTarget::Kind::File) removeStaleTempFiles(resolved_.path);
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit twice on '" + target_.string() + "'");
  committed_ = true;
  std::string data = std::move(buffer_).str();
  buffer_.str({});
  const bool in_place = resolved_.kind == OutputTarget::Kind::Stream;
  {
    std::lock_guard<std::mutex> lock(g_staging_mutex);
    if (g_staged) {
      // A second commit of the same target within one command replaces the first.
      for (auto it = g_staged->begin(); it != g_staged->end(); ++it) {
        if (it->final_path == resolved_.path) {
          g_staged->erase(it);
          break;
        }
      }
      Staged s;
      s.given_path = target_;
      s.final_path = resolved_.path;
      s.in_place = in_place;
      if (in_place) s.data = std::move(data);
      else s.temp = writeTempFile(resolved_.path, data);
      g_staged->push_back(std::move(s));
      return;
    }
  }
  if (in_place) {
    writeInPlace(resolved_.path, data);
  } else {
    auto temp = writeTempFile(resolved_.path, data);
    renameOnto(*temp, resolved_.path);
  }
}

void writeFileAtomically(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

OutputStaging::OutputStaging() {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  if (g_staged) throw std::logic_error("OutputStaging: a scope is already active");
  g_staged = new std::vector<Staged>;
}

OutputStaging::~OutputStaging() {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  delete g_staged;  // the guards remove the temporary files that were never renamed
  g_staged = nullptr;
}

void OutputStaging::commitAll() {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  if (!g_staged) return;
  for (auto& s : *g_staged) {
    if (s.in_place) writeInPlace(s.final_path, s.data);
    else renameOnto(*s.temp, s.final_path);
  }
  g_staged->clear();
}

fs::path findReadablePath(const fs::path& path) {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  if (g_staged) {
    for (const auto& s : *g_staged) {
      if (!s.in_place && (s.given_path == path || s.final_path == path)) return s.temp->path();
    }
  }
  return path;
}

TempFileGuard::TempFileGuard(const fs::path& path) : path_(path), slot_(registerTempPath(path)) {}

TempFileGuard::~TempFileGuard() {
  if (!released_) ::unlink(path_.c_str());
  static_cast<Slot*>(slot_)->state.store(0);
}

void TempFileGuard::release() { released_ = true; }

void removeStaleTempFiles(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + name.size();
    long pid = 0;
    const auto [ptr, ec] = std::from_chars(first, last, pid);
    if (ec != std::errc() || ptr != last || pid <= 0) continue;
    if (pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    const fs::path p = dir / name;
    struct stat st {};
    if (::lstat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(p.c_str());
  }
  ::closedir(d);
}

void ensureOutputDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  if (fs::exists(fs::symlink_status(dir, ec)) || fs::exists(dir, ec)) {
    throw InputError("--out: '" + dir.string() + "' exists and is not a directory");
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create directory '" + dir.string() + "': " + ec.message());
}

namespace testing {
void setWriteFunction(WriteFunction f) { g_write = f; }
}  // namespace testing

}  // namespace trotlab
