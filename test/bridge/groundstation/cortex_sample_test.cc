// Tests bridge/groundstation/cortex_sample.cc: the angle wrap and the ZYX Euler angles
// of a rotation R_ned_frd.
#include "bridge/groundstation/cortex_sample.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace hexsim::groundstation {
namespace {

constexpr double kPi = 3.14159265358979323846;

// R_ned_frd = Rz(psi) Ry(theta) Rx(phi), from elementary rotations.
Eigen::Matrix3d RotationZyx(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(CortexSampleTest, DefaultSampleIsAtRestAtTheOrigin) {
  const CortexSample s;
  EXPECT_EQ(s.t_s, 0.0);
  EXPECT_EQ(s.p_ned_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.euler_rad, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.v_frd_m_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.w_frd_rad_s, Eigen::Vector3d::Zero());
}

TEST(CortexSampleTest, WrapPiKeepsAnglesInsideTheHalfOpenRange) {
  EXPECT_EQ(WrapPi(0.0), 0.0);
  EXPECT_NEAR(WrapPi(1.0), 1.0, 1e-15);
  EXPECT_NEAR(WrapPi(-3.0), -3.0, 1e-15);
  // +pi maps to -pi, and odd multiples of pi to the edge, inside the range.
  EXPECT_EQ(WrapPi(kPi), -kPi);
  EXPECT_EQ(WrapPi(-kPi), -kPi);
  for (int k = -5; k <= 5; k += 2) {
    const double w = WrapPi(k * kPi);
    EXPECT_GE(w, -kPi) << k;
    EXPECT_LT(w, kPi) << k;
    EXPECT_NEAR(std::fabs(w), kPi, 1e-12) << k;
  }
  EXPECT_NEAR(WrapPi(kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_NEAR(WrapPi(-kPi - 0.25), kPi - 0.25, 1e-12);
}

TEST(CortexSampleTest, WrapPiOfRandomAnglesDiffersByWholeTurns) {
  // GIVEN seeded random angles over many turns, and angles just beside odd multiples
  // of pi (where fmod can round onto +pi)
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int k = 0; k < 2000; ++k) {
    double a = u(rng);
    if (k % 4 == 0) a = std::nextafter((2 * (k % 31) - 31) * kPi, k % 8 == 0 ? 1e9 : -1e9);
    const double w = WrapPi(a);
    // THEN the result lies in [-pi, pi) and is the input plus a whole number of turns
    EXPECT_GE(w, -kPi) << a;
    EXPECT_LT(w, kPi) << a;
    const double turns = (a - w) / (2 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-12) << a;
  }
}

TEST(CortexSampleTest, EulerAnglesOfElementaryRotations) {
  // Heading alone, roll alone, pitch alone.
  EXPECT_TRUE(EulerZyxFromRotation(RotationZyx(0, 0, 0.5)).isApprox(Eigen::Vector3d(0, 0, 0.5), 1e-15));
  EXPECT_TRUE(EulerZyxFromRotation(RotationZyx(0.3, 0, 0)).isApprox(Eigen::Vector3d(0.3, 0, 0), 1e-15));
  EXPECT_TRUE(EulerZyxFromRotation(RotationZyx(0, -0.2, 0)).isApprox(Eigen::Vector3d(0, -0.2, 0), 1e-15));
  // Facing south: psi at the edge of [-pi, pi).
  const double psi_south = EulerZyxFromRotation(RotationZyx(0, 0, kPi))[2];
  EXPECT_GE(psi_south, -kPi);
  EXPECT_LT(psi_south, kPi);
  EXPECT_NEAR(std::fabs(psi_south), kPi, 1e-12);
}

TEST(CortexSampleTest, EulerAnglesRoundTripForRandomRotations) {
  // GIVEN seeded random Euler angles away from the gimbal lock
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-1.5, 1.5);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d e(angle(rng), pitch(rng), angle(rng));
    // WHEN a rotation is built from them and taken apart again
    const Eigen::Vector3d back = EulerZyxFromRotation(RotationZyx(e[0], e[1], e[2]));
    // THEN the angles come back
    EXPECT_NEAR(back[0], e[0], 1e-9) << k;
    EXPECT_NEAR(back[1], e[1], 1e-9) << k;
    EXPECT_NEAR(back[2], e[2], 1e-9) << k;
  }
}

TEST(CortexSampleTest, PitchIsClampedWhenRoundingPushesSinPastOne) {
  // GIVEN a nose-straight-up rotation whose R(2, 0) rounding put just past -1
  Eigen::Matrix3d R = RotationZyx(0, kPi / 2, 0);
  R(2, 0) = -1.0 - 1e-15;
  // THEN theta is +pi/2 exactly, not NaN
  EXPECT_EQ(EulerZyxFromRotation(R)[1], std::asin(1.0));
  R(2, 0) = 1.0 + 1e-15;
  EXPECT_EQ(EulerZyxFromRotation(R)[1], std::asin(-1.0));
}

}  // namespace
}  // namespace hexsim::groundstation
