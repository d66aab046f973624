#include "sim/app/child_process.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "bridge/wire/pty.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

std::string Temp(const char* name) { return scratch::Path("child_process_test", name); }

TEST(ChildProcessTest, ReportsExitCodeAndOutput) {
  ChildProcess child({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, Temp("c_out"),
                     Temp("c_err"));
  ChildExit exit;
  for (int i = 0; i < 500 && !child.Poll(&exit); ++i) usleep(10000);
  EXPECT_TRUE(exit.exited);
  EXPECT_EQ(exit.code, 3);
  EXPECT_EQ(exit.Describe(), "exit code 3");
  EXPECT_NE(TailOfFile(Temp("c_err"), 5).find("err"), std::string::npos);
}

TEST(ChildProcessTest, WaitReturnsOnceTheChildEndsAndFalseAtTheTimeout) {
  // GIVEN a child that ends after 0.2 s
  ChildProcess child({"/bin/sh", "-c", "sleep 0.2; exit 4"}, Temp("w_out"), Temp("w_err"));
  ChildExit exit;
  // THEN a wait of 10 ms times out, and a long one returns its exit code
  EXPECT_FALSE(child.Wait(0.01, &exit));
  EXPECT_TRUE(child.Wait(30.0, &exit));
  EXPECT_TRUE(exit.exited);
  EXPECT_EQ(exit.code, 4);
  // AND once it has ended, waiting returns at once with the same exit
  ChildExit again;
  EXPECT_TRUE(child.Wait(0.0, &again));
  EXPECT_EQ(again.code, 4);
}

TEST(ChildProcessTest, TerminateEndsAHungChild) {
  std::remove(Temp("h_out").c_str());
  ChildProcess child({"/bin/sh", "-c", "trap '' TERM; echo ready; sleep 30"}, Temp("h_out"),
                     Temp("h_err"));
  // Wait until the trap is installed, so SIGTERM is really ignored.
  for (int i = 0; i < 500 && TailOfFile(Temp("h_out"), 1).empty(); ++i) usleep(10000);
  const ChildExit exit = child.Terminate(SIGTERM, 0.3);
  EXPECT_TRUE(exit.signaled);
  EXPECT_EQ(exit.signal, SIGKILL);
}

TEST(ChildProcessTest, PeakRssIsTheChildsOwnAndZeroOnceItEnded) {
  // GIVEN a parent with 64 MB resident, and a small child started from it
  std::vector<char> ballast(64 << 20, 1);
  ChildProcess child({"/bin/sleep", "5"}, Temp("rss.out"), Temp("rss.err"));
  // WHEN its peak RSS is read while it runs, once the program has loaded (just after
  // the exec it is a few pages)
  double rss_mb = 0.0;
  for (int i = 0; i < 100 && rss_mb <= 0.1; ++i) {
    rss_mb = child.PeakRssMb();
    if (rss_mb <= 0.1) usleep(10000);
  }
  // THEN it is the sleep's own megabyte or two, not the parent's copy
  EXPECT_GT(rss_mb, 0.1);
  EXPECT_LT(rss_mb, 16.0);
  EXPECT_EQ(ballast[12345], 1);
  child.Terminate(SIGTERM, 2.0);
  EXPECT_EQ(child.PeakRssMb(), 0.0);
}

TEST(ChildProcessTest, WaitForOutputGivesTheFirstGroupOfTheMatchingLine) {
  // GIVEN a child that prints a few lines, the port line among them, and then waits
  std::remove(Temp("w_out").c_str());
  ChildProcess child({"/bin/sh", "-c", "echo starting; sleep 0.05; echo 'gs listening on "
                                       "tcp://127.0.0.1:5123'; sleep 30"},
                     Temp("w_out"), Temp("w_err"));
  // WHEN its stdout is watched for the URL
  std::string url;
  ChildExit exit;
  const OutputWait wait =
      child.WaitForOutput(std::regex(R"(listening on (tcp://[0-9.]+:[0-9]+))"), 10.0, &url, &exit);
  // THEN the line is found and the URL is the group
  EXPECT_EQ(wait, OutputWait::kMatched);
  EXPECT_EQ(url, "tcp://127.0.0.1:5123");
  child.Terminate(SIGTERM, 2.0);
}

TEST(ChildProcessTest, WaitForOutputSeesTheChildEndAndTheStderrTail) {
  // GIVEN a child that fails before printing what is waited for
  std::remove(Temp("x_out").c_str());
  std::remove(Temp("x_err").c_str());
  ChildProcess child({"/bin/sh", "-c", "echo one >&2; echo two >&2; exit 4"}, Temp("x_out"),
                     Temp("x_err"));
  // WHEN its stdout is watched
  std::string capture = "untouched";
  ChildExit exit;
  const OutputWait wait = child.WaitForOutput(std::regex("ready"), 10.0, &capture, &exit);
  // THEN the wait reports the exit and its code, leaves the capture alone, and the
  // stderr tail has the child's last line
  EXPECT_EQ(wait, OutputWait::kExited);
  EXPECT_EQ(exit.code, 4);
  EXPECT_EQ(capture, "untouched");
  EXPECT_EQ(child.StderrTail(1), "two\n");
  EXPECT_EQ(child.StderrTail(5), "one\ntwo\n");
}

TEST(ChildProcessTest, WaitForOutputTimesOutOnASilentChild) {
  std::remove(Temp("s_out").c_str());
  ChildProcess child({"/bin/sleep", "30"}, Temp("s_out"), Temp("s_err"));
  std::string capture;
  ChildExit exit;
  EXPECT_EQ(child.WaitForOutput(std::regex("ready"), 0.05, &capture, &exit),
            OutputWait::kTimedOut);
  child.Terminate(SIGTERM, 2.0);
}

TEST(ChildProcessTest, MissingProgramIsAClearError) {
  try {
    ChildProcess child({"/nonexistent/hexfsw"}, Temp("m_out"), Temp("m_err"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hexfsw"), std::string::npos);
  }
}

// The open fds of a child that ran `ls -l /proc/self/fd` into `listing`: fd -> target.
std::map<int, std::string> ListedFds(const std::string& listing) {
  std::map<int, std::string> fds;
  std::ifstream in(listing);
  std::string line;
  const std::regex entry(R"( ([0-9]+) -> (.*)$)");
  std::smatch match;
  while (std::getline(in, line)) {
    if (std::regex_search(line, match, entry)) fds[std::stoi(match[1].str())] = match[2].str();
  }
  return fds;
}

// Runs `ls -l /proc/self/fd` as a child and returns its fds.
std::map<int, std::string> ChildFds(const std::string& out, const std::string& err) {
  std::remove(out.c_str());
  ChildProcess child({"/bin/ls", "-l", "/proc/self/fd"}, out, err);
  ChildExit exit;
  EXPECT_TRUE(child.Wait(30.0, &exit));
  EXPECT_EQ(exit.code, 0) << child.StderrTail(5);
  return ListedFds(out);
}

// The fds of this process that a child inherits (those not close-on-exec), e.g. ones
// the test runner left open.
std::set<int> OwnInheritableFds() {
  std::set<int> fds;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    const int fd = std::stoi(entry.path().filename().string());
    const int flags = ::fcntl(fd, F_GETFD);
    if (flags >= 0 && (flags & FD_CLOEXEC) == 0) fds.insert(fd);
  }
  return fds;
}

TEST(ChildProcessTest, AChildHoldsItsOutputFilesOnlyAsStdinStdoutAndStderr) {
  // GIVEN a child whose stdout and stderr go to files
  const std::string out = Temp("fds_out"), err = Temp("fds_err");
  const std::set<int> passed_on = OwnInheritableFds();
  // WHEN it lists its open fds
  const std::map<int, std::string> fds = ChildFds(out, err);
  // THEN its output files and /dev/null are open as fds 0-2 and nowhere else (beyond
  // what this process passes on anyway)
  ASSERT_EQ(fds.count(1), 1u);
  EXPECT_EQ(fds.at(1), out);
  EXPECT_EQ(fds.at(2), err);
  EXPECT_EQ(fds.at(0), "/dev/null");
  for (const auto& [fd, target] : fds) {
    if (fd <= 2 || passed_on.count(fd) > 0) continue;
    EXPECT_NE(target, out) << "fd " << fd;
    EXPECT_NE(target, err) << "fd " << fd;
    EXPECT_NE(target, "/dev/null") << "fd " << fd;
  }
}

TEST(ChildProcessTest, AChildHoldsNoFileThatWasOpenedWithoutCloseOnExec) {
  // GIVEN a file this process holds open without close-on-exec (a std::ofstream cannot
  // ask for it), e.g. a log another thread is writing
  const std::string log = Temp("open_log");
  std::ofstream open_log(log);
  ASSERT_TRUE(open_log.good());
  // WHEN a child lists its open fds
  const std::map<int, std::string> fds = ChildFds(Temp("ofs_out"), Temp("ofs_err"));
  // THEN the file is not among them
  ASSERT_FALSE(fds.empty());
  for (const auto& [fd, target] : fds) EXPECT_NE(target, log) << "fd " << fd;
}

// A pty's fds are close-on-exec from the instant they exist: a child forked by one
// thread while another creates pty pairs holds none of them.
TEST(ChildProcessTest, AChildStartedWhileAnotherThreadCreatesPtysHoldsNoneOfThem) {
  auto pty_fds = [](const std::map<int, std::string>& fds) {
    int n = 0;
    for (const auto& [fd, target] : fds) {
      if (target == "/dev/ptmx" || target.rfind("/dev/pts/", 0) == 0) ++n;
    }
    return n;
  };
  const std::string out = Temp("race_out"), err = Temp("race_err");
  // GIVEN the pty fds a child gets from this process anyway (any the test runner left
  // open), and a thread that creates and closes pty pairs without pause
  const int inherited = pty_fds(ChildFds(out, err));
  std::atomic<bool> stop{false};
  std::atomic<int> pairs{0};
  std::thread maker([&] {
    while (!stop) {
      wire::PtyPair pty;
      ++pairs;
    }
  });
  // WHEN 200 children are started meanwhile, one after the other
  int leaked = 0;
  for (int i = 0; i < 200; ++i) {
    if (pty_fds(ChildFds(out, err)) > inherited) ++leaked;
  }
  stop = true;
  maker.join();
  // THEN none holds a pty fd of ours
  EXPECT_GT(pairs.load(), 0);
  EXPECT_EQ(leaked, 0) << "of 200 children (" << pairs.load() << " pty pairs made meanwhile)";
}

TEST(TailOfFileTest, KeepsLastLines) {
  std::ofstream(Temp("tail.txt")) << "1\n2\n3\n4\n";
  EXPECT_EQ(TailOfFile(Temp("tail.txt"), 2), "3\n4\n");
}

}  // namespace
}  // namespace hexsim::app
