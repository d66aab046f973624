#include "bridge/wire/pty_answerer.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bridge/wire/serial_port.h"

namespace hexsim::wire {
namespace {

// The child's whole life; never returns.
[[noreturn]] void Answer(const std::string& slave_path, size_t request_bytes,
                         const std::vector<uint8_t>& answer, int count, int ready_fd) {
  try {
    SerialPort port(slave_path);  // opening flushes whatever is pending
    const char go = 1;
    if (::write(ready_fd, &go, 1) != 1) _exit(1);
    ::close(ready_fd);
    std::vector<uint8_t> buffer(4096);
    for (int i = 0; i < count; ++i) {
      for (size_t got = 0; got < request_bytes;) {
        if (!port.WaitReadable(2000)) _exit(1);
        got += port.Read(buffer.data(), buffer.size()).bytes;
      }
      if (port.WriteAll(answer.data(), answer.size(), 2000).status != IoStatus::kOk) _exit(1);
    }
  } catch (...) {
    _exit(1);
  }
  _exit(0);
}

}  // namespace

PtyAnswerer::PtyAnswerer(const std::string& slave_path, size_t request_bytes, std::vector<uint8_t> answer,
                         int count) {
  int ready[2];
  if (::pipe2(ready, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  pid_ = ::fork();
  if (pid_ < 0) {
    const int error = errno;
    ::close(ready[0]);
    ::close(ready[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(error));
  }
  if (pid_ == 0) {
    ::close(ready[0]);
    Answer(slave_path, request_bytes, answer, count, ready[1]);
  }
  // Only the child holds the write end now: a child that dies early ends the read.
  ::close(ready[1]);
  char go = 0;
  ssize_t n;
  do {
    n = ::read(ready[0], &go, 1);
  } while (n < 0 && errno == EINTR);
  ::close(ready[0]);
  if (n != 1) {
    Finish();
    throw std::runtime_error("the answering process could not open " + slave_path);
  }
}

PtyAnswerer::~PtyAnswerer() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

bool PtyAnswerer::Finish() {
  if (pid_ <= 0) return false;
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  pid_ = -1;
  return r > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace hexsim::wire
