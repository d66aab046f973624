// One line of a CSV log built in a fixed buffer with std::to_chars: the same text
// printf's "%.Nf", "%.Ng" and "%d" give in the C locale, about three times faster,
// with no locale lookups and no allocation. The simulator writes truth.csv rows and
// the flight software its estimate/control/camera rows with it, every IMU frame or
// MoCap sample, so the formatting is on the closed loop's critical path.
//
// A line that would overflow the buffer is cut after the last whole field that fit
// (every later field of that line is left out, so no column shifts) and marked
// overflowed() until it is written; the writers size their lines far below kCapacity.
#pragma once

#include <charconv>
#include <cstddef>
#include <cstdio>
#include <string_view>

namespace hexsim::wire {

class CsvLine {
 public:
  /// Bytes one line can hold, newline included.
  static constexpr size_t kCapacity = 1024;

  /// Appends `value` as printf("%.*f", decimals) would print it.
  CsvLine& Fixed(double value, int decimals) {
    return Put([&](char* first, char* last) {
      return std::to_chars(first, last, value, std::chars_format::fixed, decimals);
    });
  }

  /// Appends `value` as printf("%.*g", digits) would print it.
  CsvLine& General(double value, int digits) {
    return Put([&](char* first, char* last) {
      return std::to_chars(first, last, value, std::chars_format::general, digits);
    });
  }

  /// Appends an integer as printf("%lld") would print it.
  CsvLine& Int(long long value) {
    return Put([&](char* first, char* last) { return std::to_chars(first, last, value); });
  }

  /// Appends `text` verbatim (the caller keeps commas and newlines out of it).
  CsvLine& Text(std::string_view text) {
    return Put([&](char* first, char* last) {
      std::to_chars_result r{last, std::errc::value_too_large};
      if (static_cast<size_t>(last - first) >= text.size()) {
        text.copy(first, text.size());
        r = {first + text.size(), std::errc{}};
      }
      return r;
    });
  }

  /// Ends the line with '\n', writes it to `out` (buffered stdio) and starts a new one.
  /// Returns false when stdio did not take the whole line (a write error; errno says
  /// which).
  bool WriteTo(std::FILE* out) {
    buffer_[size_++] = '\n';  // Put always leaves room for it
    const bool ok = std::fwrite(buffer_, 1, size_, out) == size_;
    size_ = 0;
    fields_ = 0;
    overflowed_ = false;
    return ok;
  }

  /// The line so far, without the newline.
  std::string_view view() const { return std::string_view(buffer_, size_); }

  /// True when a field of the current line did not fit (it and all later ones are left out).
  bool overflowed() const { return overflowed_; }

 private:
  // Writes the separator and one field; leaves one byte free for the newline.
  template <typename Format>
  CsvLine& Put(Format format) {
    if (overflowed_) return *this;
    char* const end = buffer_ + kCapacity - 1;
    char* first = buffer_ + size_;
    if (fields_ > 0) {
      if (first == end) return Overflow();
      *first++ = ',';
    }
    const std::to_chars_result r = format(first, end);
    if (r.ec != std::errc{}) return Overflow();
    size_ = static_cast<size_t>(r.ptr - buffer_);
    ++fields_;
    return *this;
  }
  CsvLine& Overflow() {
    overflowed_ = true;
    return *this;
  }

  char buffer_[kCapacity];
  size_t size_ = 0;
  int fields_ = 0;
  bool overflowed_ = false;
};

}  // namespace hexsim::wire
