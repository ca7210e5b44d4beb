// A table of text cells written as CSV: a header row, then one row per record. Cells are
// written as given (the experiments' cells are numbers and plain words, never commas or quotes).
#pragma once

#include <string>
#include <vector>

#include "cspz/status.h"

namespace cspz::experiments {

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

  // REQUIRES: cells.size() == columns().size().
  void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }

  // Writes through a temporary file renamed into place; the message names the path.
  Status write(const std::string& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// A number as a CSV cell: integers exactly, others with 10 significant digits.
std::string cell(double v);
std::string cell(int64_t v);
inline std::string cell(int v) { return cell(static_cast<int64_t>(v)); }
inline std::string cell(bool v) { return v ? "1" : "0"; }

}  // namespace cspz::experiments
