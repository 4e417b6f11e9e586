#pragma once
// RunLog — the per-control-step record of a simulation run, as named columns of numbers
// (written as DIR/log.csv by `setik run`). Rows are appended in place; the column set is
// fixed when the log is created. A column may hold codes (a status, a bit set of reasons):
// it stays a number in memory and is written to CSV as the code's name (its CellText).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace setik::sim {

// The CSV text of a code column's value, e.g. 0 -> "ok". Must not contain ',' or '"'.
using CellText = std::function<std::string(double value)>;

class RunLog {
 public:
  RunLog() = default;
  explicit RunLog(std::vector<std::string> columns) : columns_(std::move(columns)), text_(columns_.size()) {}
  // `text[c]` empty: column c is written as a number.
  RunLog(std::vector<std::string> columns, std::vector<CellText> text);

  const std::vector<std::string>& columns() const { return columns_; }
  int numColumns() const { return static_cast<int>(columns_.size()); }
  std::size_t numRows() const { return columns_.empty() ? 0 : data_.size() / columns_.size(); }
  int column(std::string_view name) const;  // index, -1 when absent
  // Whether column c is written as names (text) rather than numbers.
  bool isText(int column) const { return static_cast<bool>(text_[static_cast<std::size_t>(column)]); }
  const CellText& cellText(int column) const { return text_[static_cast<std::size_t>(column)]; }

  void reserveRows(std::size_t rows) { data_.reserve(rows * columns_.size()); }
  // Start a new row (all NaN) and return a pointer to its first cell.
  double* appendRow();
  const double* row(std::size_t i) const { return data_.data() + i * columns_.size(); }
  double at(std::size_t row, int column) const { return data_[row * columns_.size() + static_cast<std::size_t>(column)]; }
  // A cell as written to CSV: "%.9g", "nan", or the name of a text column's code.
  std::string cell(std::size_t row, int column) const;

  // CSV with a header line; NaN cells are written as "nan". Throws setik::Error on I/O failure.
  void writeCsv(const std::string& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<CellText> text_;  // per column; empty: a number
  std::vector<double> data_;
};

}  // namespace setik::sim
