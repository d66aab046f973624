#include "sim/app/csv_table.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "bridge/wire/check.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = scratch::Path("csv_table_test", name);
  std::ofstream(path) << text;
  return path;
}

TEST(CsvTableTest, ReadsNumericAndTextColumns) {
  const CsvTable t = CsvTable::Read(Write("a.csv", "t_s,x,mode\n0,1.5,hover\n1,2.5,track\n"));
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.Column("x")[1], 2.5);
  EXPECT_EQ(t.TextColumn("mode")[0], "hover");
  EXPECT_THROW(t.Column("mode"), InputError);
  EXPECT_THROW(t.Column("nope"), InputError);
  EXPECT_FALSE(t.truncated_last_line());
}

TEST(CsvTableTest, TruncatedLastLineIsDropped) {
  const CsvTable t = CsvTable::Read(Write("b.csv", "t_s,x\n0,1\n1,2\n2,"));
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_TRUE(t.truncated_last_line());
}

TEST(CsvTableTest, BadRowNamesLine) {
  try {
    CsvTable::Read(Write("c.csv", "t_s,x\n0,1\n1\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvTable::Read("/nonexistent.csv"), InputError);
}

TEST(CsvTableTest, RepeatedColumnNameNamesTheColumn) {
  // Two columns of one name would share one vector of twice the rows.
  try {
    CsvTable::Read(Write("d.csv", "t_s,x,x\n0,1,2\n1,3,4\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("d.csv:1: column 'x' appears twice"), std::string::npos) << e.what();
  }
}

TEST(CsvTableTest, QuotedCellsAsRunsCsvWritesThem) {
  // GIVEN a runs.csv of a grid whose key takes lists: quoted commas, doubled quotes, an
  // empty quoted cell, and numeric columns on either side of them.
  const CsvTable t = CsvTable::Read(Write("q.csv",
                                          "run,fsw.control.lqr.q_pos_per_m2,description,tracking.n.std,exit\n"
                                          "0,\"[4, 4, 6]\",\"a \"\"quoted\"\", described hover\",0.012,0\n"
                                          "1,\"[8, 8, 12]\",\"\",0.0305,signal 9\n"
                                          "2,plain,\"\"\"\",1e-3,\"\"\n"));
  // THEN each quoted cell is one cell, unquoted, and the numbers stay numbers.
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"run", "fsw.control.lqr.q_pos_per_m2", "description",
                                                   "tracking.n.std", "exit"}));
  EXPECT_EQ(t.TextColumn("fsw.control.lqr.q_pos_per_m2"), (std::vector<std::string>{"[4, 4, 6]", "[8, 8, 12]", "plain"}));
  EXPECT_EQ(t.TextColumn("description"), (std::vector<std::string>{"a \"quoted\", described hover", "", "\""}));
  EXPECT_EQ(t.TextColumn("exit"), (std::vector<std::string>{"0", "signal 9", ""}));
  EXPECT_EQ(t.Column("run"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(t.Column("tracking.n.std"), (std::vector<double>{0.012, 0.0305, 1e-3}));
  EXPECT_FALSE(t.truncated_last_line());
}

TEST(CsvTableTest, QuotedCellRunsOverLinesAndQuotedNumbersAreNumbers) {
  // A quoted newline belongs to the cell; the line numbers of later rows stay the file's.
  const CsvTable t = CsvTable::Read(Write("ql.csv", "\"a,b\",x\n\"one\ntwo\",\"1.5\"\n,2\n"));
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"a,b", "x"}));
  EXPECT_EQ(t.TextColumn("a,b"), (std::vector<std::string>{"one\ntwo", ""}));
  EXPECT_EQ(t.Column("x"), (std::vector<double>{1.5, 2}));
  try {
    CsvTable::Read(Write("ql2.csv", "s,x\n\"one\ntwo\",1\n3\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ql2.csv:4: expected 2 cells, found 1"), std::string::npos) << e.what();
  }
}

TEST(CsvTableTest, TruncatedLastLineWithQuotesIsDropped) {
  const CsvTable t = CsvTable::Read(Write("qt.csv", "s,x\n\"a,b\",1\n\"c,d\",2"));
  EXPECT_EQ(t.rows(), 1u);
  EXPECT_TRUE(t.truncated_last_line());
  EXPECT_EQ(t.TextColumn("s")[0], "a,b");
}

// The message of the InputError that reading `text` throws.
std::string ReadError(const std::string& name, const std::string& text) {
  try {
    CsvTable::Read(Write(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CsvTableTest, BadQuotingNamesFileLineAndColumn) {
  // Never closed: named at its opening quote (line 3, byte 3), even with lines after it.
  std::string e = ReadError("u.csv", "s,x\n1,2\n3,\"abc\n4,5\n");
  EXPECT_NE(e.find("u.csv:3:3: a quoted cell that is never closed"), std::string::npos) << e;
  e = ReadError("u2.csv", "s,x\n1,\"");
  EXPECT_NE(e.find("u2.csv:2:3: a quoted cell that is never closed"), std::string::npos) << e;
  e = ReadError("u3.csv", "\"s");
  EXPECT_NE(e.find("u3.csv:1:1: a quoted cell that is never closed"), std::string::npos) << e;
  // Text after the closing quote: named at the first byte after it.
  e = ReadError("a.csv", "s,x\n\"ab\"c,1\n");
  EXPECT_NE(e.find("a.csv:2:5: text after the closing quote"), std::string::npos) << e;
  e = ReadError("a2.csv", "s,x\n1,\"a\"\"\" \n");
  EXPECT_NE(e.find("a2.csv:2:8: text after the closing quote"), std::string::npos) << e;
  // A quote inside an unquoted cell (the writer would have quoted the cell).
  e = ReadError("b.csv", "s,x\n1,ab\"c\n");
  EXPECT_NE(e.find("b.csv:2:5: a double quote inside an unquoted cell"), std::string::npos) << e;
  e = ReadError("h.csv", "s,x\"\n1,2\n");
  EXPECT_NE(e.find("h.csv:1:4: a double quote inside an unquoted cell"), std::string::npos) << e;
}

TEST(CsvTableTest, RandomCellsQuotedByTheWriterRuleReadBack) {
  // Cells drawn from the bytes that matter (seeded), written by runs.csv's rule: quoted
  // when they hold a comma, a quote or a newline, each quote doubled.
  std::mt19937 rng(7);
  const std::string alphabet = ",\"\nab1 .-";
  std::uniform_int_distribution<size_t> length(0, 6), pick(0, alphabet.size() - 1);
  const size_t columns = 4, rows = 200;
  std::vector<std::vector<std::string>> cells(columns);
  std::string text;
  for (size_t c = 0; c < columns; ++c) text += (c > 0 ? ",c" : "c") + std::to_string(c);
  text += "\n";
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns; ++c) {
      std::string cell;
      // Never a whole row of empty cells: that line would be a blank line.
      do {
        cell.clear();
        for (size_t n = length(rng); n > 0; --n) cell += alphabet[pick(rng)];
      } while (c == 0 && cell.empty());
      cells[c].push_back(cell);
      if (c > 0) text += ",";
      if (cell.find_first_of(",\"\n") == std::string::npos) {
        text += cell;
      } else {
        text += "\"";
        for (char ch : cell) text += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        text += "\"";
      }
    }
    text += "\n";
  }
  const CsvTable t = CsvTable::Read(Write("r.csv", text));
  ASSERT_EQ(t.rows(), rows);
  for (size_t c = 0; c < columns; ++c) EXPECT_EQ(t.TextColumn("c" + std::to_string(c)), cells[c]) << c;
}

TEST(InterpolateTest, LinearAndClamped) {
  const std::vector<double> x{0, 1, 2}, y{0, 10, 40};
  size_t hint = 0;
  EXPECT_DOUBLE_EQ(Interpolate(x, y, 0.5, &hint), 5.0);
  EXPECT_DOUBLE_EQ(Interpolate(x, y, 1.5, &hint), 25.0);
  EXPECT_DOUBLE_EQ(Interpolate(x, y, -1, &hint), 0.0);
  EXPECT_DOUBLE_EQ(Interpolate(x, y, 3, &hint), 40.0);
}

}  // namespace
}  // namespace hexsim::app
