#include "bridge/wire/csv_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace hexsim::wire {
namespace {

std::string Printf(const char* format, double value) {
  char text[400];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The line must read exactly as printf would have written it: logs stay byte-identical.
TEST(CsvLineTest, MatchesPrintfForRandomValues) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 20000; ++i) {
    const double value = mantissa(rng) * std::pow(10.0, exponent(rng));
    CsvLine line;
    line.General(value, 9).Fixed(value, 6).General(value, 6);
    const std::string expected =
        Printf("%.9g", value) + "," + Printf("%.6f", value) + "," + Printf("%.6g", value);
    ASSERT_EQ(line.view(), expected) << "value " << Printf("%.17g", value);
  }
}

TEST(CsvLineTest, SpecialValuesIntegersAndText) {
  CsvLine line;
  line.General(0.0, 9).General(-0.0, 9).General(std::numeric_limits<double>::infinity(), 9);
  line.General(-std::numeric_limits<double>::infinity(), 9).Fixed(1e300, 2).Int(-42).Int(0);
  line.Text("hover");
  const std::string expected = Printf("%.9g", 0.0) + "," + Printf("%.9g", -0.0) + "," +
                               Printf("%.9g", INFINITY) + "," + Printf("%.9g", -INFINITY) + "," +
                               Printf("%.2f", 1e300) + ",-42,0,hover";
  EXPECT_EQ(line.view(), expected);
  EXPECT_FALSE(line.overflowed());
}

TEST(CsvLineTest, WritesTheLineAndStartsAFreshOne) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  CsvLine line;
  line.Fixed(1.5, 3).Int(7);
  line.WriteTo(out);
  EXPECT_TRUE(line.view().empty());
  line.Text("a").Text("b");
  line.WriteTo(out);
  std::rewind(out);
  char text[64] = {};
  const size_t n = std::fread(text, 1, sizeof text - 1, out);
  std::fclose(out);
  EXPECT_EQ(std::string(text, n), "1.500,7\na,b\n");
}

TEST(CsvLineTest, AnOverlongLineKeepsItsWholeFieldsAndSaysSo) {
  CsvLine line;
  const std::string chunk(100, 'x');
  for (int i = 0; i < 20; ++i) line.Text(chunk);
  EXPECT_TRUE(line.overflowed());
  EXPECT_LT(line.view().size(), CsvLine::kCapacity);
  // Only whole fields: the kept text is a run of complete chunks and separators.
  EXPECT_EQ(line.view().size() % (chunk.size() + 1), chunk.size());
  EXPECT_EQ(line.view().size(), 10 * chunk.size() + 9);  // ten of the twenty fit
  const long kept = static_cast<long>(line.view().size());
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  line.WriteTo(out);  // still one terminated line
  EXPECT_EQ(std::ftell(out), kept + 1);
  std::fclose(out);
}

TEST(CsvLineTest, FieldsAfterOneThatDidNotFitAreLeftOutAndTheNextLineIsClean) {
  CsvLine line;
  line.Int(1).Text(std::string(CsvLine::kCapacity + 10, 'y')).Int(2).Fixed(3.0, 1);
  EXPECT_TRUE(line.overflowed());
  EXPECT_EQ(line.view(), "1");  // not "1,2,3.0": no column moves left
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  line.WriteTo(out);
  std::fclose(out);
  EXPECT_FALSE(line.overflowed());
  line.Int(4).Fixed(std::nan(""), 2).General(-std::nan(""), 9);
  EXPECT_EQ(line.view(), "4," + Printf("%.2f", std::nan("")) + "," + Printf("%.9g", -std::nan("")));
}

}  // namespace
}  // namespace hexsim::wire
