// The emulated board's serial port: connects a FlightCtrlEmulator to a pty it creates
// (software-in-the-loop; the client opens the slave path as it would /dev/ttyUSB0) or
// to an existing serial device. It moves bytes only; the caller chooses the sim time
// at which bytes are read and written (lockstep runner, test, or the real-time
// `hexsim fc-emulator` loop). When a sim-clock writer is given, the link publishes
// the sim time before it writes the bytes of any frame (docs/lockstep.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/wire/clock.h"
#include "bridge/wire/pty.h"
#include "bridge/wire/serial_port.h"

namespace hexsim::flightctrl {

/// Byte and frame counters of a link.
struct FlightCtrlLinkCounters {
  uint64_t rx_bytes = 0;        ///< bytes read from the port
  uint64_t tx_bytes = 0;        ///< bytes written to the port
  uint64_t tx_frames = 0;       ///< frames written whole
  uint64_t tx_dropped = 0;      ///< frames dropped because nobody drained the port
};

/// Outcome of one Receive or Transmit.
enum class LinkStatus {
  kOk,            ///< done (possibly nothing to do)
  kDisconnected,  ///< the device is gone (serial adapter unplugged); the link stays usable for pty
  kError,         ///< an I/O error; see last_error()
};

/// A port serving one emulator. Move-free and copy-free; the emulator and the clock
/// writer must outlive it.
class FlightCtrlLink {
 public:
  /// Creates a pty pair (raw slave) and serves the emulator on its master side.
  /// Throws std::runtime_error with the system error when no pty is available.
  static std::unique_ptr<FlightCtrlLink> CreatePty(FlightCtrlEmulator* emulator,
                                                   wire::SimClockWriter* clock = nullptr);
  /// Opens the serial device `path` at the emulator's baud in raw 8N1. Throws
  /// std::runtime_error naming `path` when it is missing or not a tty.
  static std::unique_ptr<FlightCtrlLink> OpenDevice(FlightCtrlEmulator* emulator, const std::string& path,
                                                    wire::SimClockWriter* clock = nullptr);
  ~FlightCtrlLink();
  FlightCtrlLink(const FlightCtrlLink&) = delete;
  FlightCtrlLink& operator=(const FlightCtrlLink&) = delete;

  /// Reads every byte available now (without blocking) and hands it to the emulator
  /// stamped `t_s`. A pty with no client reads as kOk with nothing.
  LinkStatus Receive(double t_s);
  /// Writes every frame the emulator has due by `t_s` (publishing t_s to the clock
  /// first, if any). A frame that finds no room in the port is dropped and counted;
  /// a partly written frame is finished before anything newer.
  LinkStatus Transmit(double t_s);
  /// Waits up to `timeout_ms` (negative: forever) until Receive would find bytes.
  bool WaitReadable(int timeout_ms);

  /// The path a client opens: the pty slave, or the device given to OpenDevice.
  const std::string& device_path() const { return path_; }
  /// The port's fd, e.g. for poll() sets.
  int fd() const { return fd_; }
  /// Byte and frame counters.
  const FlightCtrlLinkCounters& counters() const { return counters_; }
  /// Description of the last kDisconnected or kError.
  const std::string& last_error() const { return last_error_; }

 private:
  FlightCtrlLink(FlightCtrlEmulator* emulator, wire::SimClockWriter* clock);
  // Writes the unsent rest of the current frame; true when nothing is left.
  bool FlushPending(LinkStatus* status);
  // Maps an I/O result to a status, recording errors.
  LinkStatus Note(const wire::IoResult& r);

  FlightCtrlEmulator* emulator_;
  wire::SimClockWriter* clock_;
  std::unique_ptr<wire::PtyPair> pty_;
  std::unique_ptr<wire::SerialPort> port_;
  int fd_ = -1;
  std::string path_;
  std::array<uint8_t, wire::mk::kMaxFrameBytes> pending_{};
  size_t pending_size_ = 0;
  size_t pending_sent_ = 0;
  int64_t last_published_us_ = -1;
  FlightCtrlLinkCounters counters_;
  std::string last_error_;
};

}  // namespace hexsim::flightctrl
