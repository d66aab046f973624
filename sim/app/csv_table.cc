#include "sim/app/csv_table.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "sim/app/yaml_reader.h"

namespace hexsim::app {
namespace {

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size();
}

}  // namespace

CsvTable CsvTable::Read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  CsvTable table;
  table.path_ = path;
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (content.empty()) throw InputError(path + ": file is empty (no header line)");
  // A file that does not end in a newline was cut mid-row: drop that row.
  if (content.back() != '\n') {
    const size_t last = content.find_last_of('\n');
    table.truncated_ = last != std::string::npos;
    content = last == std::string::npos ? content : content.substr(0, last + 1);
  }
  std::istringstream lines(content);
  std::string header;
  std::getline(lines, header);
  const std::vector<std::string> names = SplitCells(header);
  if (names.empty()) throw InputError(path + ":1: empty header line");

  std::vector<std::vector<std::string>> cells_by_column(names.size());
  std::string line;
  int line_no = 1;
  while (std::getline(lines, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> cells = SplitCells(line);
    if (cells.size() != names.size()) {
      throw InputError(path + ":" + std::to_string(line_no) + ": expected " +
                       std::to_string(names.size()) + " cells, found " +
                       std::to_string(cells.size()));
    }
    for (size_t c = 0; c < names.size(); ++c) cells_by_column[c].push_back(std::move(cells[c]));
    ++table.rows_;
  }
  // A column is numeric when every cell parses as a number.
  for (size_t c = 0; c < names.size(); ++c) {
    std::vector<double> numbers(cells_by_column[c].size());
    bool numeric = true;
    for (size_t r = 0; r < numbers.size() && numeric; ++r) {
      numeric = ParseNumber(cells_by_column[c][r], &numbers[r]);
    }
    if (numeric) table.numeric_[names[c]] = std::move(numbers);
    table.text_[names[c]] = std::move(cells_by_column[c]);
  }
  return table;
}

bool CsvTable::Has(const std::string& name) const { return text_.count(name) != 0; }

const std::vector<double>& CsvTable::Column(const std::string& name) const {
  const auto it = numeric_.find(name);
  if (it == numeric_.end()) {
    throw InputError(path_ + ": " + (Has(name) ? "non-numeric" : "missing") + " column '" +
                     name + "'");
  }
  return it->second;
}

const std::vector<std::string>& CsvTable::TextColumn(const std::string& name) const {
  const auto it = text_.find(name);
  if (it == text_.end()) throw InputError(path_ + ": missing column '" + name + "'");
  return it->second;
}

double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq,
                   size_t* hint) {
  if (x.empty()) return 0.0;
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  size_t i = hint != nullptr ? *hint : 0;
  if (i >= x.size() - 1 || x[i] > xq) i = 0;
  while (i + 1 < x.size() && x[i + 1] < xq) ++i;
  if (hint != nullptr) *hint = i;
  const double span = x[i + 1] - x[i];
  const double w = span > 0.0 ? (xq - x[i]) / span : 0.0;
  return y[i] + w * (y[i + 1] - y[i]);
}

}  // namespace hexsim::app
