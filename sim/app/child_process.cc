#include "sim/app/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>

#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {

ChildExit FromStatus(int status) {
  ChildExit e;
  if (WIFEXITED(status)) {
    e.exited = true;
    e.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signaled = true;
    e.signal = WTERMSIG(status);
  }
  return e;
}

double WallNow_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void SleepSeconds(double s) {
  timespec ts{static_cast<time_t>(s), static_cast<long>((s - static_cast<time_t>(s)) * 1e9)};
  nanosleep(&ts, nullptr);
}

}  // namespace

std::string ChildExit::Describe() const {
  if (exited) return "exit code " + std::to_string(code);
  if (signaled) return std::string("killed by signal ") + strsignal(signal);
  return "still running";
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path,
                           const std::string& stderr_path)
    : stdout_path_(stdout_path), stderr_path_(stderr_path) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
  if (::access(argv[0].c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot run '" + argv[0] + "': " + std::strerror(errno));
  }
  // An error pipe with O_CLOEXEC tells the parent whether exec succeeded.
  int error_pipe[2];
  if (::pipe2(error_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  // Built before the fork: the child must not allocate (another thread may hold the
  // allocator's lock at the moment of the fork).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid_ == 0) {
    // Child: die with the parent, redirect output, exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    // The files are opened close-on-exec: the program gets them as fds 0-2 (dup2 clears
    // the flag on the copy) and nowhere else.
    const int out = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (out >= 0) ::dup2(out, STDOUT_FILENO);
    if (err >= 0) ::dup2(err, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    // Nothing else goes with the program: every other fd is marked close-on-exec, also
    // those opened without the flag (a std::ofstream's, an fd the parent was given).
    // Linux 5.11 or later; on older kernels the flags the fds were opened with decide.
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    ::execv(args[0], args.data());
    const int code = errno;
    (void)!::write(error_pipe[1], &code, sizeof(code));
    ::_exit(127);
  }
  ::close(error_pipe[1]);
  int code = 0;
  const ssize_t n = ::read(error_pipe[0], &code, sizeof(code));
  ::close(error_pipe[0]);
  if (n == sizeof(code)) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    throw std::runtime_error("cannot exec '" + argv[0] + "': " + std::strerror(code));
  }
}

ChildProcess::~ChildProcess() {
  if (!reaped_ && pid_ > 0) Terminate(SIGTERM, 2.0);
}

bool ChildProcess::Poll(ChildExit* exit) {
  if (reaped_) {
    *exit = exit_;
    return true;
  }
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    exit_ = FromStatus(status);
    *exit = exit_;
    return true;
  }
  return false;
}

OutputWait ChildProcess::WaitForOutput(const std::regex& pattern, double timeout_s,
                                       std::string* capture, ChildExit* exit) {
  HEXSIM_CHECK(capture != nullptr && exit != nullptr);
  const double deadline_s = WallNow_s() + timeout_s;
  while (WallNow_s() < deadline_s) {
    // The whole file each time: the child may still be writing the line.
    std::ifstream in(stdout_path_);
    std::string line;
    std::smatch match;
    while (std::getline(in, line)) {
      if (std::regex_search(line, match, pattern)) {
        *capture = match.size() > 1 ? match[1].str() : match[0].str();
        return OutputWait::kMatched;
      }
    }
    if (Poll(exit)) return OutputWait::kExited;
    SleepSeconds(0.005);
  }
  return OutputWait::kTimedOut;
}

std::string ChildProcess::StderrTail(size_t max_lines) const {
  return TailOfFile(stderr_path_, max_lines);
}

double ChildProcess::PeakRssMb() const {
  if (reaped_) return 0.0;
  std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;  // kB
  }
  return 0.0;
}

bool ChildProcess::Wait(double timeout_s, ChildExit* exit) {
  // Most children exit within milliseconds: look every millisecond at first, then every 10.
  for (double waited = 0.0; waited < timeout_s;) {
    if (Poll(exit)) return true;
    const double slice_s = waited < 0.05 ? 0.001 : 0.01;
    SleepSeconds(slice_s);
    waited += slice_s;
  }
  return Poll(exit);
}

ChildExit ChildProcess::Terminate(int signal, double grace_s) {
  ChildExit e;
  if (Poll(&e)) return e;
  ::kill(pid_, signal);
  ::kill(pid_, SIGCONT);  // a stopped child acts on the signal only once it runs again
  if (Wait(grace_s, &e)) return e;
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  reaped_ = true;
  exit_ = FromStatus(status);
  return exit_;
}

std::string TailOfFile(const std::string& path, size_t max_lines) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > max_lines) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace hexsim::app
