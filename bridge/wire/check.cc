#include "bridge/wire/check.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace hexsim {

void ThrowFieldError(std::string_view field, std::string_view rule, double value) {
  std::ostringstream message;
  message << field << " must be " << rule << ", got " << value;
  throw InputError(message.str());
}

void RequireFinitePositive(double value, std::string_view field) {
  if (!std::isfinite(value) || value <= 0.0) ThrowFieldError(field, "finite and > 0", value);
}

void RequireFiniteNonNegative(double value, std::string_view field) {
  if (!std::isfinite(value) || value < 0.0) ThrowFieldError(field, "finite and >= 0", value);
}

void RequireFinite(double value, std::string_view field) {
  if (!std::isfinite(value)) ThrowFieldError(field, "finite", value);
}

void RequireWithin(double value, double lo, double hi, std::string_view field) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream rule;
    rule << "within [" << lo << ", " << hi << "]";
    ThrowFieldError(field, rule.str(), value);
  }
}

namespace internal {

void CheckFailed(const char* file, int line, const char* condition, const char* detail) noexcept {
  if (detail != nullptr) {
    std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", file, line, condition, detail);
  } else {
    std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, condition);
  }
  std::fflush(stderr);
  std::abort();
}

}  // namespace internal
}  // namespace hexsim
