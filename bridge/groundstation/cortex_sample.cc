#include "bridge/groundstation/cortex_sample.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/constants.h"

namespace hexsim::groundstation {

double WrapPi(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  a -= kPi;
  // fmod can round to exactly +pi for inputs just below an odd multiple of pi.
  return a >= kPi ? -kPi : a;
}

Eigen::Matrix3d RotationNedFromBody(const Eigen::Vector3d& euler_rad) {
  const double cf = std::cos(euler_rad[0]), sf = std::sin(euler_rad[0]);
  const double ct = std::cos(euler_rad[1]), st = std::sin(euler_rad[1]);
  const double cp = std::cos(euler_rad[2]), sp = std::sin(euler_rad[2]);
  Eigen::Matrix3d R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,
       ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
       -st, sf * ct, cf * ct;
  return R;
}

// R = Rz(psi) Ry(theta) Rx(phi): R20 = -sin(theta), R21 = cos(theta) sin(phi),
// R22 = cos(theta) cos(phi), R10 = cos(theta) sin(psi), R00 = cos(theta) cos(psi).
Eigen::Vector3d EulerZyxFromRotation(const Eigen::Matrix3d& R) {
  const double s = std::max(-1.0, std::min(1.0, -R(2, 0)));
  const double theta = std::asin(s);
  const double phi = std::atan2(R(2, 1), R(2, 2));
  const double psi = std::atan2(R(1, 0), R(0, 0));
  return {phi, theta, WrapPi(psi)};
}

}  // namespace hexsim::groundstation
