#include "core/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"

namespace trotlab {

CsvTable CsvTable::read(const std::filesystem::path& path, const std::string& what) {
  CsvTable t;
  t.where_ = what + ": '" + path.string() + "'";
  std::istringstream in(readInputFile(findReadablePath(path), what, kMaxTableBytes));
  std::string line;
  auto next = [&]() {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next() || line.empty()) throw InputError(t.where_ + " is empty (no header row)");
  std::size_t number = 1;
  auto parse = [&]() {
    try {
      return parseCsvLine(line);
    } catch (const InputError& e) {
      throw InputError(t.where_ + " line " + std::to_string(number) + ": " + e.what());
    }
  };
  t.header_ = parse();
  while (next()) {
    ++number;
    if (line.empty()) continue;
    std::vector<std::string> cells = parse();
    if (cells.size() != t.header_.size()) {
      throw InputError(t.where_ + " line " + std::to_string(number) + " has " +
                       std::to_string(cells.size()) + " cells, its header " +
                       std::to_string(t.header_.size()));
    }
    t.rows_.push_back(std::move(cells));
  }
  return t;
}

int CsvTable::findColumn(const std::string& name) const {
  for (std::size_t k = 0; k < header_.size(); ++k)
    if (header_[k] == name) return static_cast<int>(k);
  return -1;
}

int CsvTable::getColumn(const std::string& name) const {
  const int k = findColumn(name);
  if (k < 0) throw InputError(where_ + " has no column '" + name + "'");
  return k;
}

double CsvTable::getNumber(std::size_t row, int col) const {
  const std::string& c = rows_[row][col];
  char* end = nullptr;
  const double x = std::strtod(c.c_str(), &end);
  if (c.empty() || end != c.c_str() + c.size() || !std::isfinite(x)) {
    throw InputError(where_ + " line " + std::to_string(row + 2) + ", column '" +
                     header_[col] + "': '" + c + "' is not a finite number");
  }
  return x;
}

double CsvTable::getNumberOr(std::size_t row, int col, double fallback) const {
  return rows_[row][col].empty() ? fallback : getNumber(row, col);
}

}  // namespace trotlab
