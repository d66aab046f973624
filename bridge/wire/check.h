// The kinds of error, as Drake has them (DRAKE_DEMAND and a thrown exception):
//
// - A broken internal invariant is a bug. HEXSIM_CHECK(condition) tests it in every
//   build type (it is never compiled out, unlike assert) and on failure prints
//   "FILE:LINE: check failed: CONDITION" to stderr and aborts.
// - Bad input (a file, a frame, a packet, a flag, a parameter value) is not a bug.
//   It throws hexsim::InputError, whose message names the file, line, key, field or
//   byte that is wrong; HEXSIM_REQUIRE(condition, message) throws it when the
//   condition does not hold (the message is built only then). A parameter struct's
//   validation uses the field helpers (RequireFinitePositive and its siblings), so that
//   every such message reads "FIELD must be RULE, got VALUE".
// - A file the program makes that cannot be written throws hexsim::OutputError.
// Standard library only: hexfsw and every other program may include it.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace hexsim {

/// Bad input. what() names the place and the problem, for example
/// "scenarios/hover.yaml:12: key 'imu.gyro_lowpass_hz': value -1 is outside [0, 1e+300]".
/// Derives from std::invalid_argument so that code catching that keeps working.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A file this program makes could not be written (a full disk, an I/O error, a folder
/// that is not there); what() says "cannot write PATH: REASON", REASON the system
/// error's text. hexsim's commands end with exit code 4 on it (docs/architecture.md).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError("FIELD must be RULE, got VALUE"), the one shape of the message of a
/// parameter that fails validation; `field` names the struct and member (for example
/// "CortexParams.dropout_mean_s"), VALUE is printed as an ostream prints a double.
[[noreturn]] void ThrowFieldError(std::string_view field, std::string_view rule, double value);

/// Throws InputError (as ThrowFieldError, rule "finite and > 0") unless `value` is
/// finite and > 0.
void RequireFinitePositive(double value, std::string_view field);

/// Throws InputError (as ThrowFieldError, rule "finite and >= 0") unless `value` is
/// finite and >= 0.
void RequireFiniteNonNegative(double value, std::string_view field);

/// Throws InputError (as ThrowFieldError, rule "finite") unless `value` is finite.
void RequireFinite(double value, std::string_view field);

/// Throws InputError (as ThrowFieldError, rule "within [LO, HI]") unless `value` is
/// finite and lo <= value <= hi.
void RequireWithin(double value, double lo, double hi, std::string_view field);

/// Applies `require(entry, "FIELD[i]")` to every entry of `values` (anything with size()
/// and operator[], such as an Eigen vector or a std::array), so that a failure names the
/// entry; `require` is one of the Require functions above.
template <typename Values, typename RequireEntry>
void RequireEach(const Values& values, std::string_view field, RequireEntry require) {
  for (int i = 0; i < static_cast<int>(values.size()); ++i) {
    require(static_cast<double>(values[i]), std::string(field) + "[" + std::to_string(i) + "]");
  }
}

namespace internal {

/// Prints "FILE:LINE: check failed: CONDITION" (and `detail` when not null) to stderr
/// and aborts. Called by HEXSIM_CHECK; never returns.
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const char* detail = nullptr) noexcept;

}  // namespace internal
}  // namespace hexsim

/// Aborts with file, line and condition when `condition` is false, in every build.
#define HEXSIM_CHECK(condition)                                                  \
  do {                                                                           \
    if (!(condition)) ::hexsim::internal::CheckFailed(__FILE__, __LINE__, #condition); \
  } while (false)

/// Like HEXSIM_CHECK, with a C string `detail` printed after the condition.
#define HEXSIM_CHECK_MSG(condition, detail)                                      \
  do {                                                                           \
    if (!(condition))                                                            \
      ::hexsim::internal::CheckFailed(__FILE__, __LINE__, #condition, (detail)); \
  } while (false)

/// Throws hexsim::InputError(message) when `condition` is false; `message` (anything a
/// std::string can be made from) is evaluated only then.
#define HEXSIM_REQUIRE(condition, message)                             \
  do {                                                                 \
    if (!(condition)) throw ::hexsim::InputError(std::string(message)); \
  } while (false)
