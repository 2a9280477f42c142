#include "core/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <algorithm>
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

/// Creates a new temporary file beside `final_path`: `<name>.tmp.<pid>`, or
/// `<name>.tmp.<pid>.<k>` while that name is taken (the same output staged twice). Sets
/// `temp` and returns the descriptor.
int createTempFile(const fs::path& final_path, fs::path& temp) {
  for (int k = 0;; ++k) {
    temp = final_path;
    temp += ".tmp." + std::to_string(::getpid()) + (k ? "." + std::to_string(k) : "");
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST || k > 1000) {
      throw OutputError("cannot create '" + temp.string() + "' for '" + final_path.string() +
                        "': " + errnoText(errno));
    }
  }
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
  std::unique_ptr<TempFileGuard> temp;  // File targets: written, fsync'd, closed
  std::string data;                     // Stream targets, written at commitAll()
  bool in_place = false;
};
std::mutex g_staging_mutex;
std::vector<Staged>* g_staged = nullptr;  // non-null while an OutputStaging is alive
std::vector<fs::path>* g_owned_dirs = nullptr;  // output folders of the command (--out DIR)
std::vector<fs::path>* g_created_dirs = nullptr;  // ... of those, the ones it created

constexpr const char* kManifestName = ".trotlab-outputs";

/// In an output folder the command owns, files that an earlier run wrote (listed in the
/// folder's manifest) and this one did not are removed, so that the folder holds exactly
/// one run's outputs; then the manifest lists this run's files. Files trotlab did not name
/// are never touched.
void replaceEarlierRun(const fs::path& dir, const std::vector<Staged>& staged) {
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(dir, ec);
  std::vector<std::string> names;
  for (const auto& s : staged) {
    if (s.in_place) continue;
    if (fs::weakly_canonical(s.final_path.parent_path(), ec) == canon) {
      names.push_back(s.final_path.filename().string());
    }
  }
  const fs::path manifest = dir / kManifestName;
  std::vector<std::string> removed;
  struct stat st {};
  if (::lstat(manifest.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size < (1 << 24)) {
    std::ifstream in(manifest);
    std::string name;
    while (std::getline(in, name)) {
      if (name.empty() || name.find('/') != std::string::npos || name == "." || name == ".." ||
          std::find(names.begin(), names.end(), name) != names.end()) {
        continue;
      }
      const fs::path old = dir / name;
      if (::lstat(old.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::unlink(old.c_str()) == 0) {
        removed.push_back(name);
      }
    }
  }
  if (!removed.empty()) {
    std::string list;
    for (std::size_t i = 0; i < removed.size() && i < 5; ++i) list += (i ? ", " : "") + removed[i];
    if (removed.size() > 5) list += ", ...";
    std::fprintf(stderr, "trotlab: note: removed %zu file(s) of an earlier run from %s (%s)\n",
                 removed.size(), dir.c_str(), list.c_str());
  }
  std::string text;
  for (const auto& n : names) text += n + "\n";
  // Written directly (the staging is being committed): temporary file, then rename.
  fs::path temp;
  const int fd = createTempFile(manifest, temp);
  TempFileGuard guard(temp);
  try {
    writeAll(fd, text, manifest);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputError("cannot write '" + manifest.string() + "' (close)");
  renameOnto(guard, manifest);
}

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

/// Streams into the temporary file through writeAll (so the test hook and every error
/// apply); the first error is kept and reported by AtomicFile::commit().
struct AtomicFile::FileBuffer : std::streambuf {
  FileBuffer(int fd, fs::path what) : fd_(fd), what_(std::move(what)) {
    setp(buf_, buf_ + sizeof buf_);
  }
  ~FileBuffer() override {
    if (fd_ >= 0) ::close(fd_);
  }
  int overflow(int c) override {
    if (!drain()) return traits_type::eof();
    if (c != traits_type::eof()) {
      *pptr() = static_cast<char>(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  /// Flushes, fsyncs and closes; OutputError on the first failure of the whole file.
  void finish() {
    drain();
    if (!error_.empty()) throw OutputError(error_);
    if (::fsync(fd_) != 0) {
      throw OutputError("cannot write '" + what_.string() + "' (fsync): " + errnoText(errno));
    }
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
      throw OutputError("cannot write '" + what_.string() + "' (close): " + errnoText(errno));
    }
  }

 private:
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buf_, buf_ + sizeof buf_);
    if (!error_.empty()) return false;
    if (n == 0) return true;
    try {
      writeAll(fd_, std::string(buf_, n), what_);
    } catch (const OutputError& e) {
      error_ = e.what();
      return false;
    }
    return true;
  }
  int fd_;
  fs::path what_;
  std::string error_;
  char buf_[1 << 16];
};

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)), out_(nullptr) {
  resolved_ = findOutputTarget(target_);
  if (resolved_.kind == OutputTarget::Kind::Stream) {
    out_.rdbuf(&memory_buf_);
    return;
  }
  removeStaleTempFiles(resolved_.path);
  fs::path temp;
  const int fd = createTempFile(resolved_.path, temp);
  temp_ = std::make_unique<TempFileGuard>(temp);
  file_buf_ = std::make_unique<FileBuffer>(fd, resolved_.path);
  out_.rdbuf(file_buf_.get());
}

AtomicFile::~AtomicFile() {
  out_.rdbuf(nullptr);
  file_buf_.reset();  // closes the descriptor; temp_ then removes the file
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit twice on '" + target_.string() + "'");
  committed_ = true;
  const bool in_place = resolved_.kind == OutputTarget::Kind::Stream;
  std::string data;
  if (in_place) {
    data = memory_buf_.str();
  } else {
    out_.flush();
    file_buf_->finish();
  }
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
    else s.temp = std::move(temp_);
    g_staged->push_back(std::move(s));
    return;
  }
  if (in_place) writeInPlace(resolved_.path, data);
  else renameOnto(*temp_, resolved_.path);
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
  g_owned_dirs = new std::vector<fs::path>;
  g_created_dirs = new std::vector<fs::path>;
}

OutputStaging::~OutputStaging() {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  delete g_staged;  // the guards remove the temporary files that were never renamed
  g_staged = nullptr;
  delete g_owned_dirs;
  g_owned_dirs = nullptr;
  // A failed command leaves no empty folder it made (rmdir fails on a non-empty one).
  for (auto it = g_created_dirs->rbegin(); it != g_created_dirs->rend(); ++it) ::rmdir(it->c_str());
  delete g_created_dirs;
  g_created_dirs = nullptr;
}

void OutputStaging::commitAll() {
  std::vector<Staged> staged;
  std::vector<fs::path> dirs;
  {
    std::lock_guard<std::mutex> lock(g_staging_mutex);
    if (!g_staged) return;
    for (auto& s : *g_staged) {
      if (s.in_place) writeInPlace(s.final_path, s.data);
      else renameOnto(*s.temp, s.final_path);
    }
    staged.swap(*g_staged);
    dirs = *g_owned_dirs;
    g_owned_dirs->clear();
    g_created_dirs->clear();
  }
  for (const auto& d : dirs) replaceEarlierRun(d, staged);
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
    auto [ptr, ec] = std::from_chars(first, last, pid);
    if (ec != std::errc() || pid <= 0) continue;
    if (ptr != last) {  // <pid>.<k>
      long k = 0;
      if (*ptr != '.') continue;
      const auto [ptr2, ec2] = std::from_chars(ptr + 1, last, k);
      if (ec2 != std::errc() || ptr2 != last) continue;
    }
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
  {
    std::lock_guard<std::mutex> lock(g_staging_mutex);
    if (g_owned_dirs && std::find(g_owned_dirs->begin(), g_owned_dirs->end(), dir) == g_owned_dirs->end()) {
      g_owned_dirs->push_back(dir);
    }
  }
  if (fs::is_directory(dir, ec)) return;
  if (fs::exists(fs::symlink_status(dir, ec)) || fs::exists(dir, ec)) {
    throw InputError("--out: '" + dir.string() + "' exists and is not a directory");
  }
  // Created one level at a time, so that a failed command can remove what it made.
  std::vector<fs::path> made;
  for (fs::path p = dir; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    made.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create directory '" + dir.string() + "': " + ec.message());
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  if (g_created_dirs) g_created_dirs->insert(g_created_dirs->end(), made.rbegin(), made.rend());
}

namespace testing {
void setWriteFunction(WriteFunction f) { g_write = f; }
}  // namespace testing

}  // namespace trotlab
