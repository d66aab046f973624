#include "sim/app/csv_table.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>

#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {

// One record of the file: its cells (the first `size` of `cells`, whose strings are
// reused from record to record so that a long file allocates once) and the line it
// starts on.
struct Record {
  std::vector<std::string> cells;
  size_t size = 0;
  size_t line = 0;
  // False when the file ended before the record's newline (a run that was killed).
  bool ended = true;
};

// Reads the records of a CSV file one at a time, unquoting cells as csv_table.h
// describes (RFC 4180, as runs.csv is written).
class RecordReader {
 public:
  explicit RecordReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError(path + ": cannot open file");
  }

  // Reads the next record into `record`; false at the end of the file. A line with
  // nothing on it is a record of no cells.
  bool Next(Record* record) {
    if (!std::getline(in_, line_)) return false;
    ++line_no_;
    record->size = 0;
    record->line = line_no_;
    record->ended = !in_.eof();
    if (line_.empty()) return true;
    size_t i = 0;
    for (;;) {
      std::string& cell = NewCell(record);
      if (i < line_.size() && line_[i] == '"') {
        i = QuotedCell(i, record, &cell);
      } else {
        // An unquoted cell runs to the next comma or the end of the line.
        size_t j = i;
        while (j < line_.size() && line_[j] != ',' && line_[j] != '"') ++j;
        if (j < line_.size() && line_[j] == '"') {
          throw Error(line_no_, j, "a double quote inside an unquoted cell (a cell that holds one is "
                                   "quoted whole, its quotes doubled)");
        }
        cell.assign(line_, i, j - i);
        i = j;
      }
      if (i == line_.size()) return true;
      ++i;  // the comma
    }
  }

 private:
  // The record's next cell, emptied.
  static std::string& NewCell(Record* record) {
    if (record->size == record->cells.size()) record->cells.emplace_back();
    std::string& cell = record->cells[record->size++];
    cell.clear();
    return cell;
  }

  // Unquotes the cell whose opening quote is line_[open] into `cell`, reading more
  // lines while the cell runs over them; returns the index of the comma or the end of
  // the line that follows its closing quote.
  size_t QuotedCell(size_t open, Record* record, std::string* cell) {
    const size_t open_line = line_no_;
    size_t i = open + 1;
    for (;;) {
      const size_t quote = line_.find('"', i);
      if (quote == std::string::npos) {
        // The newline is part of the cell; the file must go on.
        cell->append(line_, i, std::string::npos);
        if (!record->ended || !std::getline(in_, line_)) {
          throw Error(open_line, open, "a quoted cell that is never closed (the file ends inside it)");
        }
        ++line_no_;
        record->ended = !in_.eof();
        cell->push_back('\n');
        i = 0;
        continue;
      }
      cell->append(line_, i, quote - i);
      if (quote + 1 < line_.size() && line_[quote + 1] == '"') {
        cell->push_back('"');
        i = quote + 2;
        continue;
      }
      i = quote + 1;
      if (i < line_.size() && line_[i] != ',') {
        throw Error(line_no_, i, "text after the closing quote of a cell (a quote inside a quoted cell is doubled)");
      }
      return i;
    }
  }

  // InputError naming the file, line and column (byte `index` of that line).
  InputError Error(size_t line, size_t index, const std::string& what) const {
    return InputError(path_ + ":" + std::to_string(line) + ":" + std::to_string(index + 1) + ": " + what);
  }

  const std::string& path_;
  std::ifstream in_;
  std::string line_;
  size_t line_no_ = 0;
};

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
  Record record;
  {
    RecordReader reader(path);
    if (!reader.Next(&record) || record.size == 0) {
      throw InputError(path + ": file is empty (no header line)");
    }
    names.assign(record.cells.begin(), record.cells.begin() + static_cast<std::ptrdiff_t>(record.size));
    for (size_t c = 0; c < names.size(); ++c) {
      if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(c), names[c]) !=
          names.begin() + static_cast<std::ptrdiff_t>(c)) {
        throw InputError(path + ":" + std::to_string(record.line) + ": column '" + names[c] + "' appears twice");
      }
    }
    numeric.assign(names.size(), true);
    while (reader.Next(&record)) {
      // A last record without its newline was cut mid-row (a run that was killed).
      if (!record.ended) {
        table.truncated_ = true;
        break;
      }
      if (record.size == 0) continue;
      if (record.size != names.size()) {
        throw InputError(path + ":" + std::to_string(record.line) + ": expected " +
                         std::to_string(names.size()) + " cells, found " + std::to_string(record.size));
      }
      double value = 0.0;
      for (size_t c = 0; c < names.size(); ++c) {
        if (numeric[c] && !ParseNumber(record.cells[c], &value)) numeric[c] = false;
      }
      ++complete_rows;
    }
  }
  RecordReader reader(path);
  reader.Next(&record);
  table.columns_ = names;
  // The columns' vectors in the order of the header, so that a row is stored without
  // looking a name up.
  std::vector<std::vector<double>*> numbers(names.size(), nullptr);
  std::vector<std::vector<std::string>*> texts(names.size(), nullptr);
  for (size_t c = 0; c < names.size(); ++c) {
    if (numeric[c]) {
      numbers[c] = &table.numeric_[names[c]];
      numbers[c]->reserve(complete_rows);
    } else {
      texts[c] = &table.text_[names[c]];
      texts[c]->reserve(complete_rows);
    }
  }
  while (table.rows_ < complete_rows && reader.Next(&record)) {
    if (record.size == 0) continue;
    if (record.size != names.size()) {
      throw InputError(path + ":" + std::to_string(record.line) + ": the file changed while it was read");
    }
    for (size_t c = 0; c < names.size(); ++c) {
      if (numeric[c]) {
        double value = 0.0;
        ParseNumber(record.cells[c], &value);
        numbers[c]->push_back(value);
      } else {
        texts[c]->push_back(record.cells[c]);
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
