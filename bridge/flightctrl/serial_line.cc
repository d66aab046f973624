#include "bridge/flightctrl/serial_line.h"

#include <algorithm>

#include "bridge/wire/check.h"

namespace hexsim::flightctrl {

// 8N1: start bit, 8 data bits, stop bit.
SerialLine::SerialLine(int baud) : byte_time_s_(10.0 / static_cast<double>(baud)) {
  HEXSIM_CHECK(baud > 0);
}

double SerialLine::Transmit(double t_s, size_t bytes) {
  const double start = std::max(t_s, busy_until_s_);
  busy_until_s_ = start + static_cast<double>(bytes) * byte_time_s_;
  return busy_until_s_;
}

}  // namespace hexsim::flightctrl
