// Text files written with every failure noticed.
//
// LineFile: a file written through stdio whose failures are kept, not lost. A log that
// cannot be written (a full disk, a removed USB stick) must not end the program that
// writes it (a relay keeps relaying, a flight keeps flying) and must not go unnoticed
// either: the first failure is kept as "cannot write PATH: REASON", for the owner to
// report and to turn into its exit code.
//
// WriteWholeFile: a whole file at once, any failure thrown.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace hexsim::wire {

class LineFile {
 public:
  /// Creates (or truncates) `path`, close-on-exec. Throws OutputError
  /// (bridge/wire/check.h) "cannot write PATH: REASON" when it cannot.
  explicit LineFile(const std::string& path);
  /// Close().
  ~LineFile();
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;

  /// Appends printf-formatted text; nothing after the first failure or after Close().
  void Printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  /// Hands what was written so far to the operating system.
  void Flush();
  /// Flushes and closes the file; later calls write nothing. Idempotent.
  void Close();
  /// Empty while everything so far has been taken (after Flush or Close: has reached
  /// the file); else "cannot write PATH: REASON" for the first failure, REASON the
  /// system error's text.
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }

 private:
  // Keeps the first failure, with the text of errno value `error`.
  void Fail(int error);

  std::string path_;
  std::FILE* out_ = nullptr;
  std::string error_;
};

/// "cannot write PATH: REASON", REASON the text of errno value `error`.
std::string WriteErrorText(const std::string& path, int error);

/// Writes `bytes` to `path` (replacing it), flushes and closes it. Throws OutputError
/// (bridge/wire/check.h) "cannot write PATH: REASON" on any failure of the open, the
/// write, the flush or the close; a failure may leave a partial file.
void WriteWholeFile(const std::string& path, std::string_view bytes);

}  // namespace hexsim::wire
