#include "bridge/wire/pty.h"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace hexsim::wire {
namespace {

void CloseFd(int* fd) {
  if (*fd >= 0) {
    ::close(*fd);
    *fd = -1;
  }
}

// Sets FD_CLOEXEC so child processes (e.g. the flight software) never inherit our
// ends: otherwise closing the master here would not hang up the slave.
bool SetCloexec(int fd) {
  const int flags = ::fcntl(fd, F_GETFD);
  return flags >= 0 && ::fcntl(fd, F_SETFD, flags | FD_CLOEXEC) == 0;
}

bool SetNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  return flags >= 0 && ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

}  // namespace

// Create: openpty with raw slave termios, then make both our fds close-on-exec and
// the master non-blocking.
PtyPair::PtyPair(const PtyParams& params) {
  termios tio{};
  ::cfmakeraw(&tio);
  tio.c_cflag |= CREAD | CLOCAL;
  ::cfsetispeed(&tio, B57600);
  ::cfsetospeed(&tio, B57600);
  char name[PATH_MAX] = {};
  if (::openpty(&master_fd_, &slave_fd_, name, params.raw ? &tio : nullptr, nullptr) != 0) {
    throw std::runtime_error(std::string("cannot create a pty pair (openpty): ") +
                             std::strerror(errno));
  }
  slave_path_ = name;
  if (!SetCloexec(master_fd_) || !SetCloexec(slave_fd_) || !SetNonBlocking(master_fd_)) {
    const int e = errno;
    CloseFd(&master_fd_);
    CloseFd(&slave_fd_);
    throw std::runtime_error("cannot configure pty '" + slave_path_ + "': " + std::strerror(e));
  }
  if (!params.keep_slave_open) CloseFd(&slave_fd_);
}

PtyPair::~PtyPair() {
  CloseFd(&slave_fd_);
  CloseFd(&master_fd_);
}

PtyPair::PtyPair(PtyPair&& other) noexcept
    : master_fd_(std::exchange(other.master_fd_, -1)),
      slave_fd_(std::exchange(other.slave_fd_, -1)),
      slave_path_(std::move(other.slave_path_)) {}

PtyPair& PtyPair::operator=(PtyPair&& other) noexcept {
  if (this != &other) {
    CloseFd(&slave_fd_);
    CloseFd(&master_fd_);
    master_fd_ = std::exchange(other.master_fd_, -1);
    slave_fd_ = std::exchange(other.slave_fd_, -1);
    slave_path_ = std::move(other.slave_path_);
  }
  return *this;
}

IoResult PtyPair::ReadMaster(uint8_t* out, size_t capacity) {
  if (master_fd_ < 0) return {IoStatus::kError, 0, EBADF};
  return ReadFd(master_fd_, out, capacity);
}

IoResult PtyPair::WriteMaster(const uint8_t* data, size_t size) {
  if (master_fd_ < 0) return {IoStatus::kError, 0, EBADF};
  return WriteFd(master_fd_, data, size);
}

IoResult PtyPair::WriteAllMaster(const uint8_t* data, size_t size, int timeout_ms) {
  if (master_fd_ < 0) return {IoStatus::kError, 0, EBADF};
  return WriteAllFd(master_fd_, data, size, timeout_ms);
}

bool PtyPair::WaitMasterReadable(int timeout_ms) {
  if (master_fd_ < 0) return true;  // a read reports EBADF at once
  return WaitReadableFd(master_fd_, timeout_ms);
}

void PtyPair::CloseSlave() { CloseFd(&slave_fd_); }

void PtyPair::CloseMaster() { CloseFd(&master_fd_); }

}  // namespace hexsim::wire
