#include "core/csv_writer.hpp"

#include <stdexcept>

#include "core/error.hpp"
#include "core/json_writer.hpp"

namespace trotlab {

std::string quoteCsvField(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string q = "\"";
  for (char c : cell) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> header)
    : file_(path), header_(std::move(header)) {
  rowCells(header_);
}

void CsvWriter::row(const std::vector<double>& values) {
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (double v : values) cells.push_back(formatNumber(v, 9));
  rowCells(cells);
}

void CsvWriter::rowCells(const std::vector<std::string>& cells) {
  if (cells.size() != header_.size()) {
    throw std::logic_error("CSV row has " + std::to_string(cells.size()) + " cells, header " +
                           std::to_string(header_.size()));
  }
  auto& out = file_.stream();
  for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << quoteCsvField(cells[i]);
  out << '\n';
}

std::vector<std::string> parseCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"' && cells.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  if (quoted) throw InputError("a CSV line with an unterminated quote");
  return cells;
}

}  // namespace trotlab
