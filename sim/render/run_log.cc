#include "sim/render/run_log.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace hexsim::render {

namespace {

// Splits one CSV line at commas (the run logs never quote fields), trimming spaces and
// a trailing carriage return.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    std::string field = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\r' || field.back() == '\t')) field.pop_back();
    size_t lead = 0;
    while (lead < field.size() && (field[lead] == ' ' || field[lead] == '\t')) ++lead;
    fields.push_back(field.substr(lead));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RenderError("cannot open '" + path + "': " + std::strerror(errno));

  // Header: find each requested column.
  std::string line;
  if (!std::getline(in, line)) throw RenderError("'" + path + "' is empty (no header line)");
  const std::vector<std::string> header = SplitFields(line);
  std::vector<size_t> index;
  for (const std::string& name : names) {
    size_t i = 0;
    while (i < header.size() && header[i] != name) ++i;
    if (i == header.size()) throw RenderError("'" + path + "' has no column '" + name + "'");
    index.push_back(i);
  }

  CsvColumns table;
  table.path = path;
  table.names = names;
  table.values.assign(names.size(), {});

  // Data lines; remember whether the file ends with a newline, to tell a cut-short
  // last line from a malformed one.
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    const bool last_without_newline = in.eof();
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = SplitFields(line);
    const std::string where = "'" + path + "' line " + std::to_string(line_number);
    bool truncated = fields.size() < header.size();
    std::vector<double> row(names.size());
    for (size_t c = 0; c < names.size() && !truncated; ++c) {
      if (index[c] >= fields.size()) {
        truncated = true;
        break;
      }
      const std::string& text = fields[index[c]];
      char* end = nullptr;
      errno = 0;
      row[c] = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        if (last_without_newline) {
          truncated = true;
          break;
        }
        throw RenderError(where + " column '" + names[c] + "': '" + text + "' is not a number");
      }
    }
    if (!truncated && fields.size() != header.size()) {
      throw RenderError(where + ": " + std::to_string(fields.size()) + " fields, header has " +
                        std::to_string(header.size()));
    }
    if (truncated) {
      if (!last_without_newline) {
        throw RenderError(where + ": " + std::to_string(fields.size()) + " fields, header has " +
                          std::to_string(header.size()));
      }
      table.dropped_truncated_last_line = true;
      break;
    }
    for (size_t c = 0; c < names.size(); ++c) table.values[c].push_back(row[c]);
  }
  return table;
}

}  // namespace hexsim::render
