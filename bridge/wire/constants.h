// Mathematical constants shared by every library and test. Standard library only, so
// that hexfsw and the simulator may both include it (M_PI is POSIX, not C++17).
#pragma once

namespace hexsim {

/// pi to the precision of a double [rad per half turn].
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace hexsim
