// Text put into a line-based log (events.log, sim_events.log): one event is one line,
// whatever its message holds, so that readers (hexsim's metrics, the flight report, the
// MCAP export) can split the file at newlines.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace hexsim::wire {

/// `text` with every control character (a newline, a carriage return, ...; a tab
/// too) written as the four characters \xNN, NN its code in upper-case hex; every other
/// byte as it is. An exception's what() or a peer's bytes in a message can thus never
/// start a line of their own.
inline std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      char escaped[5];
      std::snprintf(escaped, sizeof(escaped), "\\x%02X", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace hexsim::wire
