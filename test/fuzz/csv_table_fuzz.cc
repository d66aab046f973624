// libFuzzer target for the CSV table reader the metrics use (CsvTable::Read).
//
// The input is the file. Invariants: the reader returns a table or throws
// hexsim::InputError naming the file (nothing else escapes); every column of a table
// holds rows() cells, numeric or text, and Column/TextColumn agree with Has and
// IsNumeric; a header line without quotes gives the names between its commas.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bridge/wire/check.h"
#include "sim/app/csv_table.h"
#include "test/fuzz/fuzz_check.h"

namespace {

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "csv_table_fuzz", what); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static hexsim::fuzz::ScratchFile input("csv_table_fuzz");
  input.Write(data, size);
  hexsim::app::CsvTable table;
  try {
    table = hexsim::app::CsvTable::Read(input.path());
  } catch (const hexsim::InputError& e) {
    Check(std::string(e.what()).rfind(input.path(), 0) == 0, "the error names the file");
    return 0;
  }
  // Every column holds rows() cells, numeric or text.
  for (const std::string& name : table.columns()) {
    Check(table.Has(name), "every header name is a column");
    bool other_kind_throws = false;
    if (table.IsNumeric(name)) {
      Check(table.Column(name).size() == table.rows(), "numeric column holds rows() cells");
      try {
        table.TextColumn(name);
      } catch (const hexsim::InputError&) {
        other_kind_throws = true;
      }
    } else {
      Check(table.TextColumn(name).size() == table.rows(), "text column holds rows() cells");
      try {
        table.Column(name);
      } catch (const hexsim::InputError&) {
        other_kind_throws = true;
      }
    }
    Check(other_kind_throws, "a column is numeric or text, not both");
  }
  // A header line without quotes is split on its every comma.
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string header = text.substr(0, text.find('\n'));
  if (header.find('"') == std::string::npos) {
    std::vector<std::string> names;
    size_t start = 0;
    for (;;) {
      const size_t comma = header.find(',', start);
      names.push_back(header.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    Check(names == table.columns(), "an unquoted header's names are its comma-separated cells");
  }
  return 0;
}
