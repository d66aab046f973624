#include "bridge/wire/line_file.h"

#include <cerrno>
#include <cstdarg>
#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::wire {

LineFile::LineFile(const std::string& path) : path_(path), out_(std::fopen(path.c_str(), "we")) {
  if (out_ == nullptr) throw OutputError(WriteErrorText(path, errno));
}

LineFile::~LineFile() { Close(); }

std::string WriteErrorText(const std::string& path, int error) {
  return "cannot write " + path + ": " + std::strerror(error);
}

void WriteWholeFile(const std::string& path, std::string_view bytes) {
  std::FILE* out = std::fopen(path.c_str(), "we");
  if (out == nullptr) throw OutputError(WriteErrorText(path, errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size() && std::fflush(out) == 0;
  const int error = errno;
  const bool closed = std::fclose(out) == 0;
  if (!written) throw OutputError(WriteErrorText(path, error));
  if (!closed) throw OutputError(WriteErrorText(path, errno));
}

void LineFile::Fail(int error) {
  if (error_.empty()) error_ = WriteErrorText(path_, error);
}

void LineFile::Printf(const char* format, ...) {
  if (out_ == nullptr || !error_.empty()) return;
  va_list args;
  va_start(args, format);
  const int written = std::vfprintf(out_, format, args);
  va_end(args);
  if (written < 0) Fail(errno);
}

void LineFile::Flush() {
  if (out_ != nullptr && error_.empty() && std::fflush(out_) != 0) Fail(errno);
}

void LineFile::Close() {
  if (out_ == nullptr) return;
  Flush();
  if (std::fclose(out_) != 0) Fail(errno);
  out_ = nullptr;
}

}  // namespace hexsim::wire
