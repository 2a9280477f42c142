#pragma once
// Reading back a CSV table trotlab (or a user) wrote: a header row, then rows of cells
// (RFC 4180), read whole from a regular file under the table size cap.
#include <filesystem>
#include <string>
#include <vector>

namespace trotlab {

class CsvTable {
 public:
  /// Reads `path` (its staged contents if this command wrote it); InputError naming `what` and the path if it is unreadable, empty, or a
  /// row's cell count differs from the header's.
  static CsvTable read(const std::filesystem::path& path, const std::string& what);

  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return rows_.size(); }
  /// Column index of `name`, -1 if absent (cheap).
  int findColumn(const std::string& name) const;
  /// Column index of `name`; InputError naming the file if absent.
  int getColumn(const std::string& name) const;
  const std::string& getCell(std::size_t row, int col) const { return rows_[row][col]; }
  /// The cell as a finite number; InputError naming the file, line and column otherwise.
  double getNumber(std::size_t row, int col) const;
  /// The cell as a number, or `fallback` when the cell is empty ("no result").
  double getNumberOr(std::size_t row, int col, double fallback) const;

 private:
  std::string where_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace trotlab
