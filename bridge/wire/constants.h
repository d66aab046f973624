// Mathematical and physical constants used by more than one program, each with its
// value written once. Standard library only.
#pragma once

namespace hexsim {

/// pi, to double precision.
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace hexsim
