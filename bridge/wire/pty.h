// A pseudo-terminal pair (/dev/ptmx) for software-in-the-loop runs: the simulator holds
// the master side, the flight software opens the slave path as if it were
// /dev/ttyUSB0 (with SerialPort, termios and all).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "bridge/wire/serial_port.h"

namespace hexsim::wire {

/// Settings of a pty pair.
struct PtyParams {
  /// Put the slave in raw mode at creation, so bytes written to the master before the
  /// client configures the slave are neither echoed nor translated.
  bool raw = true;
  /// Keep our own slave fd open until CloseSlave(), so that master reads do not fail
  /// with EIO while no client has the slave open yet.
  bool keep_slave_open = true;
};

/// An owned pty pair; the master is non-blocking. Move-only.
class PtyPair {
 public:
  /// Creates the pair (posix_openpt), both fds close-on-exec from the moment they are
  /// opened, so that no child process started meanwhile by another thread holds them.
  /// Throws std::runtime_error with the system error when no pty is available.
  explicit PtyPair(const PtyParams& params = {});
  ~PtyPair();
  PtyPair(PtyPair&& other) noexcept;
  PtyPair& operator=(PtyPair&& other) noexcept;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  /// Reads what the slave side wrote (at most `capacity` bytes) without blocking.
  /// kDisconnected means no process has the slave open any more (EIO).
  IoResult ReadMaster(uint8_t* out, size_t capacity);
  /// Writes to the slave side without blocking (may be partial).
  IoResult WriteMaster(const uint8_t* data, size_t size);
  /// Writes all bytes to the slave side, waiting up to `timeout_ms` per stall for room.
  IoResult WriteAllMaster(const uint8_t* data, size_t size, int timeout_ms);
  /// Waits up to `timeout_ms` (negative: forever) until ReadMaster would not block.
  bool WaitMasterReadable(int timeout_ms);

  /// Closes our slave fd (idempotent), e.g. once the client has opened the slave path,
  /// so that the client's exit shows as kDisconnected on the master.
  void CloseSlave();
  /// Closes the master (idempotent): the slave side sees a hang-up, as if the USB
  /// adapter had been unplugged.
  void CloseMaster();

  /// The master fd (-1 once closed), e.g. for poll() sets.
  int master_fd() const { return master_fd_; }
  /// Our slave fd (-1 once closed or when keep_slave_open was false).
  int slave_fd() const { return slave_fd_; }
  /// The slave device path, e.g. "/dev/pts/7"; stays valid after CloseSlave().
  const std::string& slave_path() const { return slave_path_; }

 private:
  int master_fd_ = -1;
  int slave_fd_ = -1;
  std::string slave_path_;
};

}  // namespace hexsim::wire
