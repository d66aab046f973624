// One direction of a serial line in simulation time: every byte takes 10 bits at the
// baud rate (8N1), bytes go out one after another, so frames queue and never
// interleave. A 94-byte `D` frame occupies about 16.3 ms at 57600 baud.
#pragma once

#include <cstddef>

namespace hexsim::flightctrl {

/// Tracks when one direction of the line is free again.
class SerialLine {
 public:
  /// `baud` > 0 (checked, aborts).
  explicit SerialLine(int baud);

  /// Puts `bytes` on the line, starting when it is free but not before `t_s`; returns
  /// the time the last of them has arrived at the far end.
  double Transmit(double t_s, size_t bytes);

  /// Time the last byte put on the line so far arrives (the line is idle from then).
  double busy_until_s() const { return busy_until_s_; }
  /// True when no byte is on the line at `t_s`.
  bool IdleAt(double t_s) const { return busy_until_s_ <= t_s; }
  /// Line time of one byte [s].
  double byte_time_s() const { return byte_time_s_; }

 private:
  double byte_time_s_;
  double busy_until_s_ = 0.0;
};

}  // namespace hexsim::flightctrl
