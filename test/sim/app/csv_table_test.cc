#include "sim/app/csv_table.h"

#include <gtest/gtest.h>

#include <fstream>

#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = std::string(::testing::TempDir()) + name;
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
