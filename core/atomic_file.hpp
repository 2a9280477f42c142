#pragma once
// Output files are written to a temporary name beside the target and renamed on commit(),
// so a failed run never leaves a half-written file behind.
#include <filesystem>
#include <fstream>
#include <string>

namespace trotlab {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  ///< Removes the temporary file unless commit() succeeded.
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames onto the target. Throws std::runtime_error on I/O failure.
  void commit();
  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

/// Creates an output directory (and parents); InputError if impossible.
void ensureOutputDirectory(const std::filesystem::path& dir);

}  // namespace trotlab
