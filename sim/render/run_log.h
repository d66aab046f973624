// Reading the CSV logs of a run directory (docs/run_outputs.md) for re-rendering.
#pragma once

#include <string>
#include <vector>

#include "sim/render/render_error.h"

namespace hexsim::render {

/// Selected numeric columns of one CSV file with a header line.
struct CsvColumns {
  std::string path;                        ///< the file read
  std::vector<std::string> names;          ///< the requested columns, in request order
  std::vector<std::vector<double>> values; ///< values[c][row] of column names[c]
  /// True when the file's last line was cut short (a run that ended abruptly) and was
  /// left out; every other malformed line is an error.
  bool dropped_truncated_last_line = false;

  /// Number of data rows.
  size_t rows() const { return values.empty() ? 0 : values.front().size(); }
};

/// Reads the columns `names` of the CSV file `path` (comma separated, one header line;
/// other columns may hold any text and are skipped). Throws RenderError naming the
/// file when it cannot be opened or is empty, naming the file and the column when a
/// requested column is missing from the header, and naming the file, line and column
/// when a value is not a number or a line has the wrong number of fields (a cut-short
/// last line is dropped instead, see CsvColumns).
CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names);

}  // namespace hexsim::render
