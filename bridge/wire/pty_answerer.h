// A child process on the slave side of a pty that answers every request of a fixed size
// with a fixed reply: the smallest possible stand-in for the flight software, for
// benchmarks that time the serial line itself (flightctrl_bench, hexsim bench).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hexsim::wire {

class PtyAnswerer {
 public:
  /// Forks a child that opens `slave_path` (a SerialPort: raw, flushed), then `count`
  /// times waits for `request_bytes` bytes and writes `answer`. Returns once the child
  /// has the port open. Throws std::runtime_error when the child cannot be started or
  /// cannot open the port. A child that waits more than 2 s for a request gives up.
  PtyAnswerer(const std::string& slave_path, size_t request_bytes, std::vector<uint8_t> answer, int count);
  /// Kills the child if it still runs.
  ~PtyAnswerer();
  PtyAnswerer(const PtyAnswerer&) = delete;
  PtyAnswerer& operator=(const PtyAnswerer&) = delete;

  /// Waits for the child to end; true when it answered all `count` requests.
  bool Finish();

 private:
  pid_t pid_ = -1;
};

}  // namespace hexsim::wire
