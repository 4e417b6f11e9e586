#include "setik/sim/run_log.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "setik/error.hpp"

namespace setik::sim {

int RunLog::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return static_cast<int>(i);
  return -1;
}

double* RunLog::appendRow() {
  const std::size_t start = data_.size();
  data_.resize(start + columns_.size(), std::numeric_limits<double>::quiet_NaN());
  return data_.data() + start;
}

void RunLog::writeCsv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw Error(path, "", "cannot be written");
  for (std::size_t c = 0; c < columns_.size(); ++c) std::fprintf(f, c ? ",%s" : "%s", columns_[c].c_str());
  std::fputc('\n', f);
  const std::size_t n = columns_.size();
  for (std::size_t r = 0; r < numRows(); ++r) {
    const double* row = data_.data() + r * n;
    for (std::size_t c = 0; c < n; ++c) {
      if (c) std::fputc(',', f);
      if (std::isnan(row[c])) std::fputs("nan", f);
      else std::fprintf(f, "%.9g", row[c]);
    }
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw Error(path, "", "write failed");
}

}  // namespace setik::sim
