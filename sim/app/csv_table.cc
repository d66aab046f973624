#include "sim/app/csv_table.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bridge/wire/check.h"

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
  // Two streaming passes keep memory to the numbers themselves (a 10-minute run has
  // hundreds of thousands of cells): the first checks the shape and finds the text
  // columns, the second stores the values.
  CsvTable table;
  table.path_ = path;
  std::vector<std::string> names;
  std::vector<bool> numeric;
  size_t complete_rows = 0;
  {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open file");
    std::string header;
    if (!std::getline(in, header) || header.empty()) {
      throw InputError(path + ": file is empty (no header line)");
    }
    names = SplitCells(header);
    for (size_t c = 0; c < names.size(); ++c) {
      if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(c), names[c]) !=
          names.begin() + static_cast<std::ptrdiff_t>(c)) {
        throw InputError(path + ":1: column '" + names[c] + "' appears twice");
      }
    }
    numeric.assign(names.size(), true);
    std::string line;
    int line_no = 1;
    while (std::getline(in, line)) {
      ++line_no;
      // A last line without its newline was cut mid-row (a run that was killed).
      if (in.eof()) {
        table.truncated_ = !line.empty();
        break;
      }
      if (line.empty()) continue;
      const std::vector<std::string> cells = SplitCells(line);
      if (cells.size() != names.size()) {
        throw InputError(path + ":" + std::to_string(line_no) + ": expected " +
                         std::to_string(names.size()) + " cells, found " +
                         std::to_string(cells.size()));
      }
      double value = 0.0;
      for (size_t c = 0; c < cells.size(); ++c) {
        if (numeric[c] && !ParseNumber(cells[c], &value)) numeric[c] = false;
      }
      ++complete_rows;
    }
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  table.columns_ = names;
  for (size_t c = 0; c < names.size(); ++c) {
    if (numeric[c]) {
      table.numeric_[names[c]].reserve(complete_rows);
    } else {
      table.text_[names[c]].reserve(complete_rows);
    }
  }
  while (table.rows_ < complete_rows && std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells = SplitCells(line);
    for (size_t c = 0; c < names.size(); ++c) {
      if (numeric[c]) {
        double value = 0.0;
        ParseNumber(cells[c], &value);
        table.numeric_[names[c]].push_back(value);
      } else {
        table.text_[names[c]].push_back(std::move(cells[c]));
      }
    }
    ++table.rows_;
  }
  return table;
}

bool CsvTable::Has(const std::string& name) const {
  return numeric_.count(name) != 0 || text_.count(name) != 0;
}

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
  if (it == text_.end()) {
    throw InputError(path_ + ": " + (Has(name) ? "numeric" : "missing") + " column '" + name +
                     "' where text was expected");
  }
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
