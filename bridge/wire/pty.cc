#include "bridge/wire/pty.h"

#include <fcntl.h>
#include <stdlib.h>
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

}  // namespace

// Create: both ends are opened close-on-exec from the start (openpty() sets no such
// flag, and a child process forked by another thread between the open and a later
// fcntl() would inherit the fd and keep the line alive after we close it), the master
// non-blocking, the slave in raw mode.
PtyPair::PtyPair(const PtyParams& params) {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_fd_ < 0) {
    throw std::runtime_error(std::string("cannot create a pty pair (posix_openpt): ") +
                             std::strerror(errno));
  }
  char name[PATH_MAX] = {};
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0 ||
      ::ptsname_r(master_fd_, name, sizeof(name)) != 0) {
    const int e = errno;
    CloseFd(&master_fd_);
    throw std::runtime_error(std::string("cannot create a pty pair (unlocking the slave): ") +
                             std::strerror(e));
  }
  slave_path_ = name;
  slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_fd_ < 0) {
    const int e = errno;
    CloseFd(&master_fd_);
    throw std::runtime_error("cannot open the pty slave '" + slave_path_ + "': " + std::strerror(e));
  }
  if (params.raw) {
    termios tio{};
    ::cfmakeraw(&tio);
    tio.c_cflag |= CREAD | CLOCAL;
    ::cfsetispeed(&tio, B57600);
    ::cfsetospeed(&tio, B57600);
    if (::tcsetattr(slave_fd_, TCSAFLUSH, &tio) != 0) {
      const int e = errno;
      CloseFd(&master_fd_);
      CloseFd(&slave_fd_);
      throw std::runtime_error("cannot configure pty '" + slave_path_ + "': " + std::strerror(e));
    }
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
