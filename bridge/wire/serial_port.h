// Serial transport: a termios serial port in raw 8N1, non-blocking, usable on a real
// USB-serial adapter (/dev/ttyUSB0) and on a pty slave alike; plus the small
// non-blocking fd I/O vocabulary shared with the pty pair (pty.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace hexsim::wire {

/// Outcome class of one non-blocking read or write.
enum class IoStatus {
  kOk,            ///< Some bytes moved (IoResult::bytes > 0), or a zero-length request.
  kWouldBlock,    ///< Nothing to read / no room to write right now; try again later.
  kDisconnected,  ///< The peer or device is gone (EOF, EIO, ENXIO, ENODEV, hang-up).
  kError,         ///< Any other failure; IoResult::sys_errno holds errno.
};

/// Result of one non-blocking read or write; it never throws.
struct IoResult {
  IoStatus status = IoStatus::kOk;  ///< What happened.
  size_t bytes = 0;                 ///< Bytes read or written.
  int sys_errno = 0;                ///< errno for kDisconnected/kError, 0 on EOF or success.
};

/// Returns a readable description of `result` for device `name`, e.g.
/// "/dev/ttyUSB0: device disconnected (Input/output error)".
std::string DescribeIo(const IoResult& result, const std::string& name);

/// Reads at most `capacity` bytes from non-blocking `fd` into `out`; EINTR is retried.
IoResult ReadFd(int fd, uint8_t* out, size_t capacity);

/// Writes at most `size` bytes from `data` to non-blocking `fd` (may be partial).
IoResult WriteFd(int fd, const uint8_t* data, size_t size);

/// Writes all `size` bytes to non-blocking `fd`, waiting (poll) up to `timeout_ms`
/// whenever no byte can be written (a stall timeout, restarted by each progress);
/// returns kOk with bytes == size, or the status that stopped it (kWouldBlock means a
/// stall outlasted the timeout) with the bytes written so far.
IoResult WriteAllFd(int fd, const uint8_t* data, size_t size, int timeout_ms);

/// Waits up to `timeout_ms` (negative: forever) until `fd` is readable or hung up.
/// Returns true when a read would not block (data, EOF or an error is pending); false
/// on timeout and when a signal ended the wait early, so that a loop around it sees a
/// stop flag set by a signal handler at once.
bool WaitReadableFd(int fd, int timeout_ms);

/// Returns true when `baud` is one of the standard termios rates (50 ... 4000000).
bool IsStandardBaud(int baud);

/// Line time of `bytes` bytes at `baud` in 8N1 (10 bits per byte), in seconds.
/// Precondition (checked, aborts): baud > 0.
double LineTime_s(size_t bytes, int baud);

/// Settings of a serial port.
struct SerialPortParams {
  int baud = 57600;  ///< Any standard termios rate; 57600 is the FlightCtrl default.
};

/// An open serial device in raw 8N1 mode at a standard baud, non-blocking, owned
/// (closed on destruction). Works with /dev/tty* devices and pty slaves.
class SerialPort {
 public:
  /// Opens `path` (O_RDWR | O_NOCTTY | O_NONBLOCK), sets raw 8N1, no flow control, the
  /// baud from `params`, and flushes stale input. Throws std::invalid_argument naming
  /// the rate when params.baud is not a standard rate, and std::runtime_error naming
  /// `path` and the system error when the device is missing, not a tty, or refuses the
  /// settings.
  explicit SerialPort(const std::string& path, const SerialPortParams& params = {});
  ~SerialPort();
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Reads what is available (at most `capacity` bytes) without blocking.
  /// kDisconnected means the device disappeared (unplugged USB, closed pty master).
  IoResult Read(uint8_t* out, size_t capacity);
  /// Writes what fits without blocking (may be partial).
  IoResult Write(const uint8_t* data, size_t size);
  /// Writes all bytes, waiting up to `timeout_ms` per stall for room (see WriteAllFd).
  IoResult WriteAll(const uint8_t* data, size_t size, int timeout_ms);
  /// Waits up to `timeout_ms` (negative: forever) until Read would not block.
  bool WaitReadable(int timeout_ms);
  /// Discards bytes received but not yet read.
  void FlushInput();
  /// Closes the device now (idempotent); later reads and writes report kError (EBADF).
  void Close();

  /// True while the device is open.
  bool is_open() const { return fd_ >= 0; }
  /// The underlying file descriptor (-1 when closed), e.g. for poll() sets.
  int fd() const { return fd_; }
  /// The device path given to the constructor.
  const std::string& path() const { return path_; }
  /// The configured baud rate.
  int baud() const { return baud_; }

 private:
  std::string path_;
  int baud_ = 0;
  int fd_ = -1;
};

}  // namespace hexsim::wire
