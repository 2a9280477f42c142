#pragma once
// CSV tables with a header row whose names carry units ("vx[m/s]"); written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"

namespace trotlab {

/// RFC 4180: a field holding a comma, quote or line break is quoted, quotes doubled.
std::string quoteCsvField(const std::string& cell);

/// The fields of one CSV line (RFC 4180 quoting); InputError on a malformed quote.
std::vector<std::string> parseCsvLine(const std::string& line);

/// Every CSV output goes through this writer. "No result" is an empty field (documented
/// with the column), never NaN.
class CsvWriter {
 public:
  /// Opens `path` (temporary until commit()) and writes the header.
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> header);
  /// Appends one row of numbers (9 significant digits); the size must match the header.
  void row(const std::vector<double>& values);
  /// Appends one row of pre-formatted cells (quoted as RFC 4180 needs).
  void rowCells(const std::vector<std::string>& cells);
  void commit() { file_.commit(); }
  std::size_t columns() const { return header_.size(); }

 private:
  AtomicFile file_;
  std::vector<std::string> header_;
};

}  // namespace trotlab
