#include "experiments/csv_table.h"

#include <fmt/format.h>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cspz::experiments {
namespace {

void write_row(std::ofstream& out, const std::vector<std::string>& cells) {
  for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
  out << "\n";
}

}  // namespace

Status CsvTable::write(const std::string& path) const {
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp, std::ios::trunc);
    if (!out) return Status::io_error(path + ": cannot create the file");
    write_row(out, columns_);
    for (const auto& row : rows_) write_row(out, row);
    out.flush();
    if (!out) return Status::io_error(path + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) return Status::io_error(path + ": " + ec.message());
  return Status::ok();
}

std::string cell(double v) { return fmt::format("{:.10g}", v); }
std::string cell(int64_t v) { return fmt::format("{}", v); }

}  // namespace cspz::experiments
