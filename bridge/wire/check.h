// The two kinds of error, as Drake has them (DRAKE_DEMAND and a thrown exception):
//
// - A broken internal invariant is a bug. HEXSIM_CHECK(condition) tests it in every
//   build type (it is never compiled out, unlike assert) and on failure prints
//   "FILE:LINE: check failed: CONDITION" to stderr and aborts.
// - Bad input (a file, a frame, a packet, a flag, a parameter value) is not a bug.
//   It throws hexsim::InputError, whose message names the file, line, key, field or
//   byte that is wrong; HEXSIM_REQUIRE(condition, message) throws it when the
//   condition does not hold (the message is built only then).
//
// Standard library only: hexfsw and every other program may include it.
#pragma once

#include <stdexcept>
#include <string>

namespace hexsim {

/// Bad input. what() names the place and the problem, for example
/// "scenarios/hover.yaml:12: key 'imu.gyro_lowpass_hz': value -1 is outside [0, 1e+300]".
/// Derives from std::invalid_argument so that code catching that keeps working.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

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
