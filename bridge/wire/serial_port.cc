#include "bridge/wire/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "bridge/wire/check.h"

namespace hexsim::wire {
namespace {

// Standard termios rates (Linux <termios.h>).
struct BaudEntry {
  int baud;
  speed_t speed;
};
constexpr BaudEntry kBauds[] = {
    {50, B50},           {75, B75},           {110, B110},         {134, B134},
    {150, B150},         {200, B200},         {300, B300},         {600, B600},
    {1200, B1200},       {1800, B1800},       {2400, B2400},       {4800, B4800},
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
    {3500000, B3500000}, {4000000, B4000000},
};

bool SpeedOf(int baud, speed_t* speed) {
  for (const BaudEntry& e : kBauds) {
    if (e.baud == baud) {
      *speed = e.speed;
      return true;
    }
  }
  return false;
}

// errno values that mean the device or the pty peer is gone.
bool IsDisconnectErrno(int e) {
  return e == EIO || e == ENXIO || e == ENODEV || e == EPIPE || e == ECONNRESET;
}

IoResult FromErrno(int e) {
  if (e == EAGAIN || e == EWOULDBLOCK) return {IoStatus::kWouldBlock, 0, 0};
  if (IsDisconnectErrno(e)) return {IoStatus::kDisconnected, 0, e};
  return {IoStatus::kError, 0, e};
}

std::string SystemError(const std::string& what, const std::string& path, int e) {
  return what + " '" + path + "': " + std::strerror(e);
}

}  // namespace

std::string DescribeIo(const IoResult& result, const std::string& name) {
  switch (result.status) {
    case IoStatus::kOk:
      return name + ": ok (" + std::to_string(result.bytes) + " bytes)";
    case IoStatus::kWouldBlock:
      return name + ": would block (no data or no room)";
    case IoStatus::kDisconnected:
      if (result.sys_errno == 0) return name + ": device disconnected (end of file)";
      return name + ": device disconnected (" + std::strerror(result.sys_errno) + ")";
    case IoStatus::kError:
      return name + ": I/O error (" + std::strerror(result.sys_errno) + ")";
  }
  return name + ": invalid I/O status";
}

// Reads: 0 bytes from a tty opened non-blocking means end of file (hang-up).
IoResult ReadFd(int fd, uint8_t* out, size_t capacity) {
  if (capacity == 0) return {};
  for (;;) {
    const ssize_t n = ::read(fd, out, capacity);
    if (n > 0) return {IoStatus::kOk, static_cast<size_t>(n), 0};
    if (n == 0) return {IoStatus::kDisconnected, 0, 0};
    if (errno == EINTR) continue;
    return FromErrno(errno);
  }
}

IoResult WriteFd(int fd, const uint8_t* data, size_t size) {
  if (size == 0) return {};
  for (;;) {
    const ssize_t n = ::write(fd, data, size);
    if (n >= 0) return {IoStatus::kOk, static_cast<size_t>(n), 0};
    if (errno == EINTR) continue;
    return FromErrno(errno);
  }
}

// Write loop: write what fits, then poll for room; each stall may last timeout_ms.
IoResult WriteAllFd(int fd, const uint8_t* data, size_t size, int timeout_ms) {
  size_t done = 0;
  while (done < size) {
    IoResult r = WriteFd(fd, data + done, size - done);
    if (r.status == IoStatus::kOk) {
      done += r.bytes;
      if (r.bytes > 0) continue;
    } else if (r.status != IoStatus::kWouldBlock) {
      r.bytes = done;
      return r;
    }
    pollfd pfd{fd, POLLOUT, 0};
    int ready;
    do {
      ready = ::poll(&pfd, 1, timeout_ms);
    } while (ready < 0 && errno == EINTR);
    if (ready < 0) return {IoStatus::kError, done, errno};
    if (ready == 0) return {IoStatus::kWouldBlock, done, 0};
    if ((pfd.revents & (POLLHUP | POLLERR)) != 0 && (pfd.revents & POLLOUT) == 0) {
      return {IoStatus::kDisconnected, done, EIO};
    }
    if ((pfd.revents & POLLNVAL) != 0) return {IoStatus::kError, done, EBADF};
  }
  return {IoStatus::kOk, done, 0};
}

bool WaitReadableFd(int fd, int timeout_ms) {
  pollfd pfd{fd, POLLIN, 0};
  const int ready = ::poll(&pfd, 1, timeout_ms);  // EINTR: false, the caller looks again
  return ready > 0 && (pfd.revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL)) != 0;
}

bool IsStandardBaud(int baud) {
  speed_t speed;
  return SpeedOf(baud, &speed);
}

double LineTime_s(size_t bytes, int baud) {
  HEXSIM_CHECK_MSG(baud > 0, "LineTime_s: baud must be > 0");
  return static_cast<double>(bytes) * 10.0 / static_cast<double>(baud);
}

// Open: non-blocking so that a device without carrier cannot hang us, then raw 8N1.
SerialPort::SerialPort(const std::string& path, const SerialPortParams& params)
    : path_(path), baud_(params.baud) {
  speed_t speed;
  if (!SpeedOf(params.baud, &speed)) {
    throw std::invalid_argument("serial port '" + path + "': baud rate " +
                                std::to_string(params.baud) +
                                " is not a standard rate (e.g. 9600, 57600, 115200)");
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(SystemError("cannot open serial port", path, errno));

  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const int e = errno;
    Close();
    throw std::runtime_error(SystemError("not a serial device", path, e));
  }
  // Raw mode: no line editing, echo, signals or CR/LF translation.
  ::cfmakeraw(&tio);
  // 8 data bits, no parity, 1 stop bit, receiver on, ignore modem lines, no flow control.
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CREAD | CLOCAL;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // VMIN 1 / VTIME 0: with O_NONBLOCK an empty read gives EAGAIN, so a read of 0 bytes
  // really is end of file (VMIN 0 would return 0 for "no data" as well).
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const int e = errno;
    Close();
    throw std::runtime_error(SystemError(
        "cannot set raw 8N1 at " + std::to_string(params.baud) + " baud on", path, e));
  }
  FlushInput();
}

SerialPort::~SerialPort() { Close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : path_(std::move(other.path_)), baud_(other.baud_), fd_(std::exchange(other.fd_, -1)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    Close();
    path_ = std::move(other.path_);
    baud_ = other.baud_;
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

IoResult SerialPort::Read(uint8_t* out, size_t capacity) {
  if (fd_ < 0) return {IoStatus::kError, 0, EBADF};
  return ReadFd(fd_, out, capacity);
}

IoResult SerialPort::Write(const uint8_t* data, size_t size) {
  if (fd_ < 0) return {IoStatus::kError, 0, EBADF};
  return WriteFd(fd_, data, size);
}

IoResult SerialPort::WriteAll(const uint8_t* data, size_t size, int timeout_ms) {
  if (fd_ < 0) return {IoStatus::kError, 0, EBADF};
  return WriteAllFd(fd_, data, size, timeout_ms);
}

bool SerialPort::WaitReadable(int timeout_ms) {
  if (fd_ < 0) return true;  // a read reports EBADF at once
  return WaitReadableFd(fd_, timeout_ms);
}

void SerialPort::FlushInput() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

void SerialPort::Close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace hexsim::wire
