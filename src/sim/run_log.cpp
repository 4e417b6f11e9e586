#include "setik/sim/run_log.hpp"

#include <cmath>
#include <cstdio>

#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik::sim {

RunLog::RunLog(std::vector<std::string> columns, std::vector<CellText> text)
    : columns_(std::move(columns)), text_(std::move(text)) {
  if (text_.size() != columns_.size())
    throw Error("RunLog", "text", "needs one entry per column (" + std::to_string(columns_.size()) + "), got " +
                                      std::to_string(text_.size()));
}

int RunLog::column(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return static_cast<int>(i);
  return -1;
}

double* RunLog::appendRow() {
  const std::size_t start = data_.size();
  data_.resize(start + columns_.size(), kNaN);
  return data_.data() + start;
}

std::string RunLog::cell(std::size_t row, int column) const {
  const double v = at(row, column);
  if (std::isnan(v)) return "nan";
  if (isText(column)) return cellText(column)(v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void RunLog::writeCsv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw Error(path, "", "cannot be written");
  for (std::size_t c = 0; c < columns_.size(); ++c) std::fprintf(f, c ? ",%s" : "%s", columns_[c].c_str());
  std::fputc('\n', f);
  const int n = numColumns();
  for (std::size_t r = 0; r < numRows(); ++r) {
    for (int c = 0; c < n; ++c) {
      if (c) std::fputc(',', f);
      std::fputs(cell(r, c).c_str(), f);
    }
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw Error(path, "", "write failed");
}

}  // namespace setik::sim
