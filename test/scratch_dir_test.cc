// Tests of test/scratch_dir.h: the scratch folders go when the program ends, and stay
// when a test failed, when HEXSIM_KEEP_SCRATCH asks, or in a forked child's exit. Each
// case ends a forked child with exit(), which runs the destructors of the static
// objects as the end of a test program does.
#include "test/scratch_dir.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace hexsim::scratch {
namespace {

namespace fs = std::filesystem;

enum class ChildEnd { kPass, kFail, kPassKeeping };

// Forks a child that makes a new folder and a named one, puts a file in each, ends as
// `end` says and exits; returns the two folders' paths (read back through a pipe).
std::pair<std::string, std::string> FoldersOfAChild(ChildEnd end) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    if (end == ChildEnd::kPassKeeping) ::setenv("HEXSIM_KEEP_SCRATCH", "1", 1);
    const std::string fresh = NewDir("scratch_dir_test_new");
    const std::string named = Path("scratch_dir_test_named", "file.txt");
    std::ofstream(fresh + "/file.txt") << "x";
    std::ofstream(named) << "y";
    const std::string line = fresh + "\n" + Dir("scratch_dir_test_named") + "\n";
    if (::write(fds[1], line.data(), line.size()) != static_cast<ssize_t>(line.size())) std::_Exit(3);
    ::close(fds[1]);
    if (end == ChildEnd::kFail) ADD_FAILURE() << "the child's failing test";
    std::exit(0);
  }
  ::close(fds[1]);
  std::string text;
  char buffer[512];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, n);
  ::close(fds[0]);
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const size_t cut = text.find('\n');
  if (cut == std::string::npos) return {};
  return {text.substr(0, cut), text.substr(cut + 1, text.find('\n', cut + 1) - cut - 1)};
}

TEST(ScratchDirTest, FoldersAreRemovedWithTheirFilesWhenTheProgramEnds) {
  const auto [fresh, named] = FoldersOfAChild(ChildEnd::kPass);
  ASSERT_FALSE(fresh.empty());
  EXPECT_NE(fresh, named);
  EXPECT_EQ(fs::path(fresh).parent_path(), fs::path(std::string(::testing::TempDir())).parent_path());
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_FALSE(fs::exists(named));
}

TEST(ScratchDirTest, AFailedTestKeepsThemToLookAt) {
  const auto [fresh, named] = FoldersOfAChild(ChildEnd::kFail);
  ASSERT_FALSE(fresh.empty());
  EXPECT_TRUE(fs::exists(fresh + "/file.txt"));
  EXPECT_TRUE(fs::exists(named + "/file.txt"));
  fs::remove_all(fresh);
  fs::remove_all(named);
}

TEST(ScratchDirTest, HexsimKeepScratchKeepsThem) {
  const auto [fresh, named] = FoldersOfAChild(ChildEnd::kPassKeeping);
  ASSERT_FALSE(fresh.empty());
  EXPECT_TRUE(fs::exists(fresh + "/file.txt"));
  EXPECT_TRUE(fs::exists(named + "/file.txt"));
  fs::remove_all(fresh);
  fs::remove_all(named);
}

TEST(ScratchDirTest, NewDirIsNewEachCallAndDirTheSameForAPrefix) {
  const std::string a = NewDir("scratch_dir_test_each");
  const std::string b = NewDir("scratch_dir_test_each");
  EXPECT_NE(a, b);
  EXPECT_TRUE(fs::is_directory(a));
  EXPECT_TRUE(fs::is_empty(a));
  EXPECT_EQ(Dir("scratch_dir_test_same"), Dir("scratch_dir_test_same"));
  EXPECT_EQ(Path("scratch_dir_test_same", "f"), Dir("scratch_dir_test_same") + "/f");
}

TEST(ScratchDirTest, AForkedChildLeavesItsParentsFoldersAlone) {
  const std::string mine = Dir("scratch_dir_test_parent");
  const pid_t pid = ::fork();
  if (pid == 0) std::exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(fs::is_directory(mine));
}

}  // namespace
}  // namespace hexsim::scratch
