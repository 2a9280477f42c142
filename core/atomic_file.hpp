#pragma once
// Output files, committed in one step:
// - a new or regular file is streamed into a temporary name beside it, fsync'd and renamed
//   onto it (a symlink is followed: its final target is replaced, the link kept);
// - an existing character device or FIFO is buffered and written into, in place, on commit
//   (never renamed over);
// - a directory, socket or block device where a file must go is an InputError, raised when
//   the AtomicFile is made, before anything is written.
// Temporary files are removed on failure, on SIGINT/SIGTERM/SIGHUP, and (when left by a
// process that no longer runs, e.g. after SIGKILL) by the next run that writes the same
// output. Inside an OutputStaging scope the renames wait until commitAll(), so a command
// either leaves all of its outputs, in the order it committed them, or none.
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace trotlab {

/// A write that failed (ENOSPC, EIO, short write, failed fsync or close): exit 2.
class OutputError : public InputError {
 public:
  explicit OutputError(const std::string& what) : InputError(what) {}
};

/// Where an output path really goes.
struct OutputTarget {
  enum class Kind {
    File,    ///< absent or a regular file: replaced atomically by rename
    Stream,  ///< an existing character device or FIFO: written in place
  };
  Kind kind = Kind::File;
  std::filesystem::path path;  ///< symlinks resolved
};

/// Resolves `path` (following symlinks); InputError if it cannot take a file: a directory,
/// socket or block device, a symlink loop, or a parent that is not an existing directory.
OutputTarget findOutputTarget(const std::filesystem::path& path);

/// A temporary file's path registered for removal on SIGINT/SIGTERM/SIGHUP (the handler
/// unlinks every registered path, then the signal takes its default action).
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::filesystem::path& path);
  ~TempFileGuard();  ///< Unregisters; removes the file unless release() was called.
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;
  void release();  ///< The file was renamed away: forget it.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  void* slot_;
  bool released_ = false;
};

class AtomicFile {
 public:
  /// Resolves the target (InputError if it cannot take a file) and, for a file target,
  /// creates the temporary file (registered for removal on signals).
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  ///< Removes the temporary file unless commit() succeeded.
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The file's contents (a write error is reported by commit()).
  std::ostream& stream() { return out_; }
  /// Writes the contents (temporary file, fsync, rename; or in place into a stream target).
  /// OutputError on any write failure, with nothing left behind. Inside an OutputStaging
  /// scope a file target is renamed only by commitAll().
  void commit();
  const std::filesystem::path& target() const { return target_; }

 private:
  struct FileBuffer;
  std::filesystem::path target_;
  OutputTarget resolved_;
  std::unique_ptr<TempFileGuard> temp_;  ///< file targets
  std::unique_ptr<FileBuffer> file_buf_;  ///< file targets: streams into the temporary file
  std::stringbuf memory_buf_;             ///< stream targets: written on commit
  std::ostream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

/// One command's outputs: while a staging scope is alive, AtomicFile::commit() writes and
/// fsyncs its temporary file, and commitAll() renames them all in commit order. A scope
/// destroyed without commitAll() removes its temporary files. At most one scope at a time.
class OutputStaging {
 public:
  OutputStaging();
  ~OutputStaging();
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;
  /// Renames every staged file onto its target, in the order they were committed.
  void commitAll();
};

/// Where the contents committed for `path` can be read now: its staged temporary file
/// inside an OutputStaging scope, else `path` itself (a plot reads the CSVs of its run).
std::filesystem::path findReadablePath(const std::filesystem::path& path);

/// Removes `<target>.tmp.<pid>` files beside `target` whose process no longer runs.
void removeStaleTempFiles(const std::filesystem::path& target);

/// Creates an output directory (and parents); InputError if impossible.
void ensureOutputDirectory(const std::filesystem::path& dir);

namespace testing {
/// Replaces ::write for output files (tests inject ENOSPC, EIO and short writes); nullptr
/// restores ::write.
using WriteFunction = ssize_t (*)(int fd, const void* data, size_t size);
void setWriteFunction(WriteFunction f);
}  // namespace testing

}  // namespace trotlab
