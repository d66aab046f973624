// Test helper: runs a program as a child process with its stdout and stderr captured,
// so tests can check the real hexfsw binary's messages and exit codes.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

namespace hexsim::fsw::testing {

/// A running child process with pipes on stdout and stderr.
class ChildProcess {
 public:
  /// Starts `argv[0]` with arguments `argv`; aborts the test process on fork failure.
  explicit ChildProcess(const std::vector<std::string>& argv) {
    int out[2], err[2];
    if (pipe(out) != 0 || pipe(err) != 0) std::abort();
    pid_ = fork();
    if (pid_ < 0) std::abort();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      dup2(err[1], STDERR_FILENO);
      close(out[0]);
      close(err[0]);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(out[1]);
    close(err[1]);
    out_fd_ = out[0];
    err_fd_ = err[0];
    fcntl(out_fd_, F_SETFL, O_NONBLOCK);
    fcntl(err_fd_, F_SETFL, O_NONBLOCK);
  }
  ~ChildProcess() {
    if (pid_ > 0 && exit_code_ == kRunning) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(out_fd_);
    close(err_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Collects output for up to `timeout_ms` until `text` appears on stdout; true if it did.
  bool WaitForStdout(const std::string& text, int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (out_.find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() > end) return false;
      if (!Pump(20) && !Reap()) return out_.find(text) != std::string::npos;
    }
    return true;
  }

  /// Waits up to `timeout_ms` for a stdout line starting with `prefix` and returns the
  /// rest of that line ("" on timeout).
  std::string WaitForLine(const std::string& prefix, int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      const size_t at = out_.find(prefix);
      const size_t eol = at == std::string::npos ? at : out_.find('\n', at);
      if (eol != std::string::npos) return out_.substr(at + prefix.size(), eol - at - prefix.size());
      if (!Pump(20) && !Reap()) return "";
    }
    return "";
  }

  /// Waits up to `timeout_ms` for the child to exit and returns its exit code (128 +
  /// signal when killed by one), or -1 on timeout.
  int Wait(int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (exit_code_ == kRunning) {
      Pump(20);
      if (!Reap()) break;
      if (std::chrono::steady_clock::now() > end) return -1;
    }
    while (Pump(0)) {
    }
    return exit_code_;
  }

  /// Sends `signal_number` to the child.
  void Signal(int signal_number) { kill(pid_, signal_number); }

  const std::string& out() const { return out_; }
  const std::string& err() const { return err_; }

 private:
  static constexpr int kRunning = -1000;

  // Collects the exit status if the child has exited; true while it still runs.
  bool Reap() {
    if (exit_code_ != kRunning) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }

  // Reads what the pipes hold, waiting up to `timeout_ms`; true when bytes were read.
  bool Pump(int timeout_ms) {
    pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
    if (poll(fds, 2, timeout_ms) <= 0) return false;
    bool any = false;
    char buffer[4096];
    for (int i = 0; i < 2; ++i) {
      const ssize_t n = read(fds[i].fd, buffer, sizeof(buffer));
      if (n > 0) {
        (i == 0 ? out_ : err_).append(buffer, static_cast<size_t>(n));
        any = true;
      }
    }
    return any;
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  int exit_code_ = kRunning;
  std::string out_;
  std::string err_;
};

/// Runs `argv` to completion (at most `timeout_ms`), returning the exit code; output
/// lands in `*out` and `*err` when given.
inline int RunToCompletion(const std::vector<std::string>& argv, int timeout_ms, std::string* out = nullptr,
                           std::string* err = nullptr) {
  ChildProcess child(argv);
  const int code = child.Wait(timeout_ms);
  if (out) *out = child.out();
  if (err) *err = child.err();
  return code;
}

}  // namespace hexsim::fsw::testing
