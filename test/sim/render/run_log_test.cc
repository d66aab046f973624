#include "sim/render/run_log.h"
#include "test/scratch_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace hexsim::render {
namespace {

namespace fs = std::filesystem;

class RunLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch::NewDir("hexsim_run_log_test");
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(RunLogTest, ReadsRequestedColumnsAndSkipsTextColumns) {
  const std::string path = Write("c.csv", "t_s,mode,x,y\n0,hover,1.5,-2\n0.025, track ,2.5e-1,3\n");
  const CsvColumns c = ReadCsvColumns(path, {"y", "t_s"});
  ASSERT_EQ(c.rows(), 2u);
  EXPECT_DOUBLE_EQ(c.values[0][0], -2.0);
  EXPECT_DOUBLE_EQ(c.values[0][1], 3.0);
  EXPECT_DOUBLE_EQ(c.values[1][1], 0.025);
  EXPECT_FALSE(c.dropped_truncated_last_line);
}

TEST_F(RunLogTest, DropsACutShortLastLine) {
  const std::string path = Write("c.csv", "t_s,x,y\n0,1,2\n0.1,1.5,2.5\n0.2,1.");
  const CsvColumns c = ReadCsvColumns(path, {"t_s", "y"});
  EXPECT_EQ(c.rows(), 2u);
  EXPECT_TRUE(c.dropped_truncated_last_line);
}

TEST_F(RunLogTest, ErrorsNameFileLineAndColumn) {
  auto message = [&](const std::string& text, const std::vector<std::string>& names) {
    const std::string path = Write("bad.csv", text);
    try {
      ReadCsvColumns(path, names);
    } catch (const RenderError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("t_s,x\n0,1\n0.1,abc\n0.2,3\n", {"t_s", "x"});
  EXPECT_NE(m.find("bad.csv' line 3 column 'x'"), std::string::npos) << m;
  m = message("t_s,x\n0,1\n", {"t_s", "y"});
  EXPECT_NE(m.find("no column 'y'"), std::string::npos) << m;
  m = message("t_s,x\n0,1,7\n0.1,2\n", {"t_s", "x"});
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  m = message("", {"t_s"});
  EXPECT_NE(m.find("empty"), std::string::npos) << m;
  try {
    ReadCsvColumns((dir_ / "missing.csv").string(), {"t_s"});
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace hexsim::render
