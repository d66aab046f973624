// A small reader for the CSV files hexsim and hexfsw write: the run directory's files
// (header line + numeric rows) and a sweep's runs.csv.
//
// Cells are split on commas and quoted as RFC 4180 does, the rule runs.csv is written
// with (sim/app/sweep.cc): a cell that holds a comma, a double quote or a newline is
// written inside double quotes, each of its double quotes doubled. So `"[4, 4, 6]"` is
// the one cell `[4, 4, 6]`, `"say ""hi"""` is `say "hi"`, `""` is the empty cell, and a
// quoted cell may run over several lines (a record ends at the first newline outside
// quotes). Lines are ended by '\n' alone (no '\r' is removed); a line with nothing on
// it is skipped.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace hexsim::app {

/// A numeric CSV table held column-wise.
class CsvTable {
 public:
  /// Reads `path`. A column whose cells are all numbers is numeric; any other (for
  /// example a `mode` column) is kept as text, each cell unquoted. A truncated last
  /// line (a run that was killed) is dropped and reported by truncated_last_line().
  /// Throws InputError naming the file when it is missing, empty, a column name
  /// appears twice, or a row has the wrong number of cells (with its line number); and
  /// naming the file, line and column (the 1-based byte in that line) when a quoted
  /// cell is never closed (the line and column of its opening quote), text follows a
  /// cell's closing quote, or an unquoted cell holds a double quote.
  static CsvTable Read(const std::string& path);

  /// True when the table has a column named `name`.
  bool Has(const std::string& name) const;
  /// The numeric column `name`. Throws InputError naming the file and column if absent.
  const std::vector<double>& Column(const std::string& name) const;
  /// The text column `name` (a column with a non-numeric cell; every cell unquoted).
  /// Throws InputError naming the file and column when it is absent or numeric.
  const std::vector<std::string>& TextColumn(const std::string& name) const;
  /// True when the table has a numeric column named `name`.
  bool IsNumeric(const std::string& name) const { return numeric_.count(name) > 0; }
  /// The column names in the order of the header line.
  const std::vector<std::string>& columns() const { return columns_; }
  size_t rows() const { return rows_; }
  bool truncated_last_line() const { return truncated_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  size_t rows_ = 0;
  bool truncated_ = false;
  std::vector<std::string> columns_;
  std::map<std::string, std::vector<double>> numeric_;
  std::map<std::string, std::vector<std::string>> text_;
};

/// Linear interpolation of `y(x)` at `xq`; `x` ascending. Clamps outside the range.
double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq,
                   size_t* hint);

}  // namespace hexsim::app
