// Reading the experiments' CSV files back in tests: a header row and rows of plain cells.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace cspz::testing {

struct CsvFile {
  std::vector<std::string> columns;
  std::vector<std::map<std::string, std::string>> rows;
};

inline std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// An empty CsvFile when the file cannot be read.
inline CsvFile read_csv_file(const std::string& path) {
  CsvFile f;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return f;
  f.columns = split_cells(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_cells(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < f.columns.size() && i < cells.size(); ++i) row[f.columns[i]] = cells[i];
    f.rows.push_back(std::move(row));
  }
  return f;
}

// True when the file starts with the PNG signature and holds more than a trivial image.
inline bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  return bytes.size() > 2000 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

}  // namespace cspz::testing
