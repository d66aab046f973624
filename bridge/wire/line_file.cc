#include "bridge/wire/line_file.h"

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <stdexcept>

namespace hexsim::wire {

LineFile::LineFile(const std::string& path) : path_(path), out_(std::fopen(path.c_str(), "we")) {
  if (out_ == nullptr) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
}

LineFile::~LineFile() { Close(); }

void LineFile::Fail(int error) {
  if (error_.empty()) error_ = "cannot write " + path_ + ": " + std::strerror(error);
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
