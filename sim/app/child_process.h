// A child process (hexfsw) started with fork/exec, its output sent to files, and
// never left behind: it dies with hexsim (PR_SET_PDEATHSIG) and the destructor ends it.
#pragma once

#include <sys/types.h>

#include <regex>
#include <string>
#include <vector>

namespace hexsim::app {

/// How a child ended.
struct ChildExit {
  bool exited = false;    ///< ended by exit(); `code` holds the exit status
  bool signaled = false;  ///< ended by a signal; `signal` holds it
  int code = 0;
  int signal = 0;
  /// "exit code N" or "killed by signal NAME".
  std::string Describe() const;
};

/// What ChildProcess::WaitForOutput saw.
enum class OutputWait {
  kMatched,   ///< a line of the child's stdout matched
  kExited,    ///< the child ended first
  kTimedOut,  ///< neither, within the timeout
};

/// One running child process.
class ChildProcess {
 public:
  /// Starts `argv[0]` with `argv`, stdin from /dev/null, stdout appended to
  /// `stdout_path` and stderr to `stderr_path`; the child gets no other fd of this
  /// process (Linux 5.11 or later; before, those opened close-on-exec). Throws std::runtime_error naming the program when it cannot be
  /// started (missing, not executable).
  ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path,
               const std::string& stderr_path);
  /// Ends the child (SIGTERM, then SIGKILL after 2 s) if it still runs.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Non-blocking check: returns true (and fills `exit`) once the child has ended.
  bool Poll(ChildExit* exit);
  /// Waits up to `timeout_s` of wall time, looking every 5 ms, until a line of the
  /// child's stdout file matches `pattern` (std::regex_search). On kMatched `*capture`
  /// holds the pattern's first group (the whole match when it has none); on kExited
  /// `*exit` says how the child ended. Preconditions: `capture` and `exit` not null.
  OutputWait WaitForOutput(const std::regex& pattern, double timeout_s, std::string* capture,
                           ChildExit* exit);
  /// The last `max_lines` lines the child wrote to its stderr file.
  std::string StderrTail(size_t max_lines) const;
  /// Waits up to `timeout_s` for the child to end: returns true (and fills `exit`) once
  /// it has, false when it still runs at the timeout.
  bool Wait(double timeout_s, ChildExit* exit);
  /// Sends `signal`, then waits up to `grace_s` for the child to end; sends SIGKILL if
  /// it has not. Returns how it ended.
  ChildExit Terminate(int signal, double grace_s);
  pid_t pid() const { return pid_; }
  /// The running child's peak resident set size since its exec (VmHWM of
  /// /proc/PID/status) [MB]; 0 once it has ended or when it cannot be read. (The
  /// rusage of a reaped child would also count the copy of the parent it was between
  /// fork and exec.)
  double PeakRssMb() const;

 private:
  std::string stdout_path_;
  std::string stderr_path_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  ChildExit exit_;
};

/// The last `max_lines` lines of a text file ("" if it cannot be read).
std::string TailOfFile(const std::string& path, size_t max_lines);

}  // namespace hexsim::app
