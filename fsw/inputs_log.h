// hexfsw's side of inputs.log (the format: bridge/wire/inputs_log.h, docs/inputs_log.md):
// the recorder the live devices and the replay both feed, writing through the RunLog so
// that inputs.log is flushed, fsync'd and checked as the CSV files are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bridge/wire/inputs_log.h"

namespace hexsim::fsw {

class RunLog;

/// Writes records to a RunLog's inputs.log; remembers the newest clock reading for the
/// records that read none. Not copyable.
class InputRecorder {
 public:
  /// Records to `log` (precondition: not null, outlives the recorder).
  explicit InputRecorder(RunLog* log);
  InputRecorder(const InputRecorder&) = delete;
  InputRecorder& operator=(const InputRecorder&) = delete;

  /// Writes the header (once, first); `t0_us` is the clock reading taken at start-up.
  void Header(int64_t t0_us, const std::vector<wire::InputHeaderEntry>& entries);
  /// A clock reading.
  void Clock(int64_t t_us);
  /// A serial read of `size` bytes stamped `t_us`.
  void SerialRx(int64_t t_us, const uint8_t* data, size_t size);
  /// A failed serial read.
  void SerialRxFailed(int64_t t_us, uint8_t status, int32_t sys_errno);
  /// A failed serial write, the `ordinal`-th.
  void SerialTxFailed(uint64_t ordinal, uint8_t status, int32_t sys_errno);
  /// A wait that found the Ground Station link readable.
  void GsWake(bool serial_ready);
  /// One Ground Station receive at `t_us`: the connection state afterwards, the verdict
  /// counters when they changed and the packets, each encoded unsigned.
  void GsReceive(int64_t t_us, const wire::GsReceiveRecord& record);
  /// A refused send, the `ordinal`-th.
  void GsTxFailed(uint64_t ordinal, bool connected);
  /// The stop signal.
  void Stop(int32_t signal_number);

  /// The newest clock reading recorded [us].
  int64_t last_t_us() const { return last_t_us_; }

 private:
  void Write(wire::InputRecordType type, int64_t t_us);

  RunLog* log_;
  int64_t last_t_us_ = 0;
  std::vector<uint8_t> payload_;  // the payload being built
  std::vector<uint8_t> record_;   // the record
};

}  // namespace hexsim::fsw
