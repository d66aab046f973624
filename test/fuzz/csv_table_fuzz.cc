// libFuzzer target for the CSV table reader the metrics use (CsvTable::Read).
//
// The input is the file. Invariants: the reader returns a table or throws
// hexsim::InputError naming the file (nothing else escapes); every column of a table
// holds rows() cells, numeric or text, and Column/TextColumn agree with Has.
#include <cstddef>
#include <cstdint>
#include <string>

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
  // The header's names, as the reader splits them.
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string header = text.substr(0, text.find('\n'));
  size_t start = 0;
  for (;;) {
    const size_t comma = header.find(',', start);
    const std::string name = header.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    Check(table.Has(name), "every header name is a column");
    bool numeric = true;
    try {
      Check(table.Column(name).size() == table.rows(), "numeric column holds rows() cells");
    } catch (const hexsim::InputError&) {
      numeric = false;
    }
    if (!numeric) Check(table.TextColumn(name).size() == table.rows(), "text column holds rows() cells");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return 0;
}
