// Tests sim/rotor_forces.cc: eq. (1)-(3), (7) summed over the rotors against eq. (8)-(12).
#include "bridge/wire/constants.h"
#include "sim/rotor_forces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include "sim/frames.h"

namespace hexsim::sim {
namespace {

// A HexaKopter laid out as in models/hexakopter.xml: hubs at l1, angle -(i*60 deg) in FLU,
// h above the CoM, thrust axes up.
struct Layout {
  VehicleParams p;
  RotorVectors r;
  RotorVectors axis;
};

Layout MakeLayout() {
  Layout l;
  l.p.k_F = 0.00017;
  l.p.k_M = 2.72e-6;
  l.p.lambda_1 = 1e-4;
  l.p.lambda_2_prime = 3e-5;
  l.p.mu_1 = 2e-6;
  l.p.mu_2_prime = 1e-6;
  l.p.arm_length_m = 0.28;
  l.p.h_m = 0.045;
  l.p.epsilon = {1, -1, 1, -1, 1, -1};
  for (int i = 0; i < kNumRotors; ++i) {
    const double a = -i * kPi / 3.0;
    l.r[i] = Eigen::Vector3d(l.p.arm_length_m * std::cos(a), l.p.arm_length_m * std::sin(a), l.p.h_m);
    l.axis[i] = Eigen::Vector3d::UnitZ();
  }
  return l;
}

TEST(RotorWrench, HoverThrustBalancesWeightWithNoMoment) {
  const Layout l = MakeLayout();
  const double m = 2.0, g = 9.81;
  RotorInputs in;
  in.omega.fill(std::sqrt(m * g / (6.0 * l.p.k_F)));
  const BodyWrench w = RotorWrench(l.p, l.r, l.axis, in);
  EXPECT_NEAR(w.force_body_N.z(), m * g, 1e-12);
  EXPECT_NEAR(w.force_body_N.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(w.torque_body_N_m.norm(), 0.0, 1e-12);
}

TEST(RotorWrench, MotorThrustScaleScalesThatRotorsThrustAndReactionTorque) {
  // GIVEN rotor 6 at 85% (motor_thrust_scale) and only rotor 6 spinning, at rest,
  // WHEN the wrench is computed, THEN its thrust is 0.85 k_F omega^2 and its moment is
  // r_6 x f plus 0.85 of the reaction torque; with all six spinning, the total thrust
  // lacks 0.15 k_F omega^2 and the vehicle is pushed toward rotor 6 (roll left, nose down).
  Layout l = MakeLayout();
  l.p.motor_thrust_scale = {1, 1, 1, 1, 1, 0.85};
  const double omega = 140.0;
  RotorInputs in;
  in.omega[5] = omega;
  const BodyWrench w = RotorWrench(l.p, l.r, l.axis, in);
  const double thrust = 0.85 * l.p.k_F * omega * omega;
  EXPECT_NEAR((w.force_body_N - Eigen::Vector3d(0, 0, thrust)).norm(), 0.0, 1e-12);
  // Reaction -k_M eps omega^2 k_b with k_b = -z (FLU) and eps_6 = -1: -z.
  const Eigen::Vector3d reaction(0, 0, -0.85 * l.p.k_M * omega * omega);
  EXPECT_NEAR((w.torque_body_N_m - (l.r[5].cross(w.force_body_N) + reaction)).norm(), 0.0, 1e-12);

  in.omega.fill(omega);
  const BodyWrench all = RotorWrench(l.p, l.r, l.axis, in);
  EXPECT_NEAR(all.force_body_N.z(), 5.85 * l.p.k_F * omega * omega, 1e-9);
  EXPECT_LT(all.torque_body_N_m.x(), 0.0);  // rotor 6 is on the left (+y): left side down
  EXPECT_GT(all.torque_body_N_m.y(), 0.0);  // and in front (+x): nose down
}

TEST(RotorWrench, ForceSumIsEq8ForRandomStates) {
  // GIVEN random rotor speeds, air velocity and body rates, WHEN the per-rotor model is
  // summed, THEN it equals eq. (8): -k_F sum(w^2) k_b - sum(w)(lambda_1 v_perp - lambda_2'
  // Omega x k_b) + r lambda_1 sum(w_i AG_i) x k_b (all in FRD), to rounding.
  const Layout l = MakeLayout();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> speed(60.0, 230.0), vel(-3.0, 3.0), rate(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial) {
    RotorInputs in;
    for (double& w : in.omega) w = speed(rng);
    in.v_air_flu_m_s = Eigen::Vector3d(vel(rng), vel(rng), vel(rng));
    in.w_flu_rad_s = Eigen::Vector3d(rate(rng), rate(rng), rate(rng));
    const BodyWrench w = RotorWrench(l.p, l.r, l.axis, in);

    const Eigen::Vector3d k_b(0, 0, 1);
    const Eigen::Vector3d v = FrdFromFlu(in.v_air_flu_m_s);
    const Eigen::Vector3d omega = FrdFromFlu(in.w_flu_rad_s);
    const Eigen::Vector3d v_perp(v.x(), v.y(), 0.0);
    double sum_w = 0.0, sum_w2 = 0.0;
    Eigen::Vector3d sum_w_ag = Eigen::Vector3d::Zero();
    for (int i = 0; i < kNumRotors; ++i) {
      sum_w += in.omega[i];
      sum_w2 += in.omega[i] * in.omega[i];
      const Eigen::Vector3d ag = FrdFromFlu(l.r[i]) + l.p.h_m * k_b;  // AG_i = GG_i - GA, GA = -h k_b
      sum_w_ag += in.omega[i] * ag;
    }
    const Eigen::Vector3d eq8 = -l.p.k_F * sum_w2 * k_b -
                                sum_w * (l.p.lambda_1 * v_perp - l.p.lambda_2_prime * omega.cross(k_b)) +
                                omega.z() * l.p.lambda_1 * sum_w_ag.cross(k_b);
    EXPECT_LT((FrdFromFlu(w.force_body_N) - eq8).norm(), 1e-12 * eq8.norm()) << trial;
  }
}

TEST(RotorWrench, YawMomentFollowsEq12ThirdRow) {
  // eq. (12), third row at rest: N_frd = -k_M (w1^2 - w2^2 + w3^2 - w4^2 + w5^2 - w6^2).
  const Layout l = MakeLayout();
  RotorInputs in;
  in.omega = {150, 130, 150, 130, 150, 130};
  const BodyWrench w = RotorWrench(l.p, l.r, l.axis, in);
  const double expected = -l.p.k_M * 3.0 * (150.0 * 150.0 - 130.0 * 130.0);
  EXPECT_NEAR(FrdFromFlu(w.torque_body_N_m).z(), expected, 1e-12);
  EXPECT_LT(expected, 0.0);
}

TEST(RotorWrench, RollAndPitchMomentsFollowEq12) {
  // eq. (12) rows 1-2 at rest: L = -k_F l2 (w2^2 + w3^2 - w5^2 - w6^2),
  // M = -k_F l1 (w4^2 - w1^2) - k_F l3 (w3^2 + w5^2 - w2^2 - w6^2).
  const Layout l = MakeLayout();
  RotorInputs in;
  in.omega = {140, 150, 135, 160, 128, 145};
  const BodyWrench w = RotorWrench(l.p, l.r, l.axis, in);
  auto sq = [&](int i) { return in.omega[i - 1] * in.omega[i - 1]; };
  const double l1 = l.p.arm_length_m, l2 = l1 * std::sin(kPi / 3), l3 = l1 * std::cos(kPi / 3);
  const double L = -l.p.k_F * l2 * (sq(2) + sq(3) - sq(5) - sq(6));
  const double M = -l.p.k_F * l1 * (sq(4) - sq(1)) - l.p.k_F * l3 * (sq(3) + sq(5) - sq(2) - sq(6));
  EXPECT_NEAR(FrdFromFlu(w.torque_body_N_m).x(), L, 1e-12);
  EXPECT_NEAR(FrdFromFlu(w.torque_body_N_m).y(), M, 1e-12);
}

TEST(RotorWrench, FailedRotorAndGroundEffect) {
  const Layout l = MakeLayout();
  RotorInputs in;
  in.omega.fill(140.0);
  in.v_air_flu_m_s = Eigen::Vector3d(1.0, 0.5, 0.0);
  in.failed[0] = true;
  const BodyWrench failed = RotorWrench(l.p, l.r, l.axis, in);
  EXPECT_NEAR(failed.force_body_N.z(), 5.0 * l.p.k_F * 140.0 * 140.0, 1e-12);
  EXPECT_NEAR(failed.force_body_N.x(), -5.0 * 140.0 * l.p.lambda_1 * 1.0, 1e-12);
  in.failed[0] = false;
  in.thrust_gain.fill(1.1);
  const BodyWrench ge = RotorWrench(l.p, l.r, l.axis, in);
  EXPECT_NEAR(ge.force_body_N.z(), 1.1 * 6.0 * l.p.k_F * 140.0 * 140.0, 1e-12);
  EXPECT_NEAR(ge.force_body_N.x(), -6.0 * 140.0 * l.p.lambda_1 * 1.0, 1e-12);
}

}  // namespace
}  // namespace hexsim::sim
