// Tests of bridge/wire/line_file.h: text reaches the file, and the first failure is kept.
#include "bridge/wire/line_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bridge/wire/check.h"
#include "test/scratch_dir.h"

namespace hexsim::wire {
namespace {

using ::testing::HasSubstr;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(LineFileTest, WritesFormattedLinesAndFlushHandsThemToTheFile) {
  const std::string path = scratch::Path("line_file_test", "good.csv");
  LineFile file(path);
  file.Printf("a,%d\n", 1);
  file.Flush();
  EXPECT_EQ(ReadFile(path), "a,1\n");
  file.Printf("%.3f\n", 0.5);
  file.Close();
  file.Close();
  file.Printf("after close\n");
  EXPECT_EQ(ReadFile(path), "a,1\n0.500\n");
  EXPECT_EQ(file.error(), "");
  EXPECT_EQ(file.path(), path);
}

TEST(LineFileTest, TheFirstFailureIsKeptNamingThePathAndTheSystemsReason) {
  // GIVEN a file that is a link to /dev/full (every write fails with ENOSPC)
  const std::string path = scratch::Path("line_file_test", "full.csv");
  ASSERT_EQ(::symlink("/dev/full", path.c_str()), 0);
  LineFile file(path);
  // WHEN a line goes out (stdio buffers it, so the failure shows at the flush)
  file.Printf("row\n");
  EXPECT_EQ(file.error(), "");
  file.Flush();
  // THEN the error says which file and why, and stays the first one
  EXPECT_EQ(file.error(), "cannot write " + path + ": No space left on device");
  file.Printf("more\n");
  file.Close();
  EXPECT_EQ(file.error(), "cannot write " + path + ": No space left on device");
}

TEST(LineFileTest, AFileThatCannotBeCreatedThrowsNamingIt) {
  const std::string path = scratch::Dir("line_file_test") + "/no_such_folder/x.csv";
  try {
    LineFile file(path);
    FAIL() << "created " << path;
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write " + path + ": No such file or directory"));
  }
}

}  // namespace
}  // namespace hexsim::wire
