// Tests of fsw/control/flatness.cc: eq. (25)/(28) and their inverses, the flatness round
// trip from trajectories, and the saturation limits of the u_c -> nu map.
#include "bridge/wire/constants.h"
#include "fsw/control/flatness.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fsw/control/trajectories.h"

namespace hexsim::fsw {
namespace {

// Limits wide enough never to act on the accelerations used below.
CommandLimits WideLimits() {
  CommandLimits l;
  l.accel_max_horizontal_m_s2 = 100.0;
  l.accel_max_up_m_s2 = 100.0;
  l.accel_max_down_m_s2 = 100.0;
  l.max_tilt_rad = 1.5;
  l.thrust_min_N = 0.0;
  l.thrust_max_N = 1000.0;
  l.yaw_rate_max_rad_s = 100.0;
  return l;
}

TEST(FlatnessTest, RotationIsZyxEulerAndOrthonormal) {
  const double phi = 0.3, theta = -0.2, psi = 2.5;
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d R = RotationBodyToNed(phi, theta, psi);
  EXPECT_TRUE(R.isApprox(expected, 1e-14));
  EXPECT_TRUE((R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-14));
}

TEST(FlatnessTest, HoverNeedsWeightAndLevelAttitude) {
  const FlatnessParams p;
  const ThrustAttitude ta = InvertTranslational(Eigen::Vector3d::Zero(), 1.0, p);
  EXPECT_NEAR(ta.thrust_N, p.mass_kg * p.gravity_m_s2, 1e-12);
  EXPECT_NEAR(ta.phi_rad, 0.0, 1e-15);
  EXPECT_NEAR(ta.theta_rad, 0.0, 1e-15);
}

TEST(FlatnessTest, SignsFollowFrdAndNed) {
  // Accelerating north at heading 0 pitches the nose down (theta < 0); accelerating east
  // rolls right (phi > 0); climbing (d'' < 0) needs more than the weight.
  const FlatnessParams p;
  EXPECT_LT(InvertTranslational(Eigen::Vector3d(1, 0, 0), 0.0, p).theta_rad, 0.0);
  EXPECT_GT(InvertTranslational(Eigen::Vector3d(0, 1, 0), 0.0, p).phi_rad, 0.0);
  EXPECT_GT(InvertTranslational(Eigen::Vector3d(0, 0, -1), 0.0, p).thrust_N,
            p.mass_kg * p.gravity_m_s2);
  // At heading east (pi/2) accelerating east is a forward acceleration: nose down.
  const ThrustAttitude east = InvertTranslational(Eigen::Vector3d(0, 1, 0), kPi / 2, p);
  EXPECT_LT(east.theta_rad, 0.0);
  EXPECT_NEAR(east.phi_rad, 0.0, 1e-12);
}

TEST(FlatnessTest, RandomRoundTripRecoversAcceleration) {
  // GIVEN random accelerations and headings; WHEN inverted and fed to eq. (25); THEN the
  // same acceleration comes back to 1e-9.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> acc(-6.0, 6.0), ang(-kPi, kPi);
  const FlatnessParams p;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d a(acc(rng), acc(rng), acc(rng));
    const double psi = ang(rng);
    const ThrustAttitude ta = InvertTranslational(a, psi, p);
    const Eigen::Vector3d back = AccelerationFromThrust(ta.thrust_N, ta.phi_rad, ta.theta_rad, psi, p);
    ASSERT_LT((back - a).norm(), 1e-9) << i;
  }
}

TEST(FlatnessTest, HeadingRateInverseRoundTrip) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> tilt(-1.2, 1.2), rate(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const double phi = tilt(rng), theta = tilt(rng), q = rate(rng), psi_rate = rate(rng);
    const double r = YawRateFromHeadingRate(psi_rate, phi, theta, q);
    ASSERT_NEAR(HeadingRateFromBodyRates(phi, theta, q, r), psi_rate, 1e-12) << i;
  }
}

// The flatness round trip: trajectory -> (T, phi, theta, r) -> accelerations via eq. (25)
// and heading rate via eq. (28) recover the trajectory's own values.
void ExpectTrajectoryRoundTrip(const Trajectory& trajectory, double q_rad_s) {
  const FlatnessParams p;
  const CommandLimits limits = WideLimits();
  for (double t = 0.0; t <= trajectory.duration_s(); t += 0.05) {
    const TrajectorySample s = trajectory.At(t);
    Eigen::Vector4d u_c;
    u_c << s.a_ned_m_s2, s.psi_rate_rad_s;
    // The current attitude used by the eq. (28) inverse: the commanded one.
    const ThrustAttitude now = InvertTranslational(s.a_ned_m_s2, s.psi_rad, p);
    const LimitedCommand cmd =
        MapToAttitudeCommand(u_c, s.psi_rad, now.phi_rad, now.theta_rad, q_rad_s, p, limits);
    ASSERT_EQ(cmd.saturation, 0u) << t;
    const Eigen::Vector3d a = AccelerationFromThrust(
        cmd.command.thrust_N, cmd.command.phi_rad, cmd.command.theta_rad, s.psi_rad, p);
    ASSERT_LT((a - s.a_ned_m_s2).norm(), 1e-9) << "t = " << t;
    ASSERT_NEAR(HeadingRateFromBodyRates(cmd.command.phi_rad, cmd.command.theta_rad, q_rad_s,
                                         cmd.command.r_rad_s),
                s.psi_rate_rad_s, 1e-9)
        << "t = " << t;
    ASSERT_LT((cmd.u_c_applied - u_c).norm(), 1e-9);
  }
}

TEST(FlatnessTest, TrajectoryRoundTripFigureEight) {
  FigureEightParams f;
  f.speed_m_s = 1.0;
  f.half_length_m = 1.5;
  ExpectTrajectoryRoundTrip(FigureEightTrajectory({Eigen::Vector3d(1, -1, -1), 0.4}, f), 0.1);
}

TEST(FlatnessTest, TrajectoryRoundTripWaypointsWithHeading) {
  WaypointsParams w;
  w.waypoints = {{Eigen::Vector3d(1, 0, -1), 1.0, 0.5}, {Eigen::Vector3d(0, 2, -1.5), -2.5, 0.0}};
  w.max_speed_m_s = 1.0;
  w.max_yaw_rate_rad_s = 0.8;
  ExpectTrajectoryRoundTrip(WaypointsTrajectory({Eigen::Vector3d(0, 0, -0.5), 0.0}, w), -0.2);
}

TEST(FlatnessTest, NoLimitActiveGivesExactInverse) {
  const FlatnessParams p;
  const Eigen::Vector4d u_c(0.5, -0.3, -0.4, 0.2);
  const LimitedCommand cmd = MapToAttitudeCommand(u_c, 0.7, 0.05, -0.02, 0.01, p, CommandLimits());
  EXPECT_EQ(cmd.saturation, 0u);
  const ThrustAttitude ta = InvertTranslational(u_c.head<3>(), 0.7, p);
  EXPECT_NEAR(cmd.command.thrust_N, ta.thrust_N, 1e-12);
  EXPECT_NEAR(cmd.command.phi_rad, ta.phi_rad, 1e-12);
  EXPECT_NEAR(cmd.command.theta_rad, ta.theta_rad, 1e-12);
  EXPECT_NEAR(cmd.command.r_rad_s, YawRateFromHeadingRate(0.2, 0.05, -0.02, 0.01), 1e-15);
}

// Returns the tilt angle of a command: the angle between k_b and the vertical.
double Tilt(const AttitudeCommand& c) { return std::acos(std::cos(c.phi_rad) * std::cos(c.theta_rad)); }

// Checks that the command realises u_c_applied through eq. (25).
void ExpectConsistent(const LimitedCommand& cmd, double psi, const FlatnessParams& p) {
  const Eigen::Vector3d a = AccelerationFromThrust(cmd.command.thrust_N, cmd.command.phi_rad,
                                                   cmd.command.theta_rad, psi, p);
  EXPECT_LT((a - cmd.u_c_applied.head<3>()).norm(), 1e-9);
}

TEST(FlatnessTest, HorizontalAccelerationLimit) {
  const FlatnessParams p;
  CommandLimits l;
  l.accel_max_horizontal_m_s2 = 1.0;
  const LimitedCommand cmd = MapToAttitudeCommand(Eigen::Vector4d(3, 4, 0, 0), 0.0, 0, 0, 0, p, l);
  EXPECT_EQ(cmd.saturation, kSatAccelHorizontal);
  EXPECT_NEAR(cmd.u_c_applied.head<2>().norm(), 1.0, 1e-12);
  EXPECT_NEAR(cmd.u_c_applied(0) / cmd.u_c_applied(1), 0.75, 1e-12);  // direction kept
  ExpectConsistent(cmd, 0.0, p);
}

TEST(FlatnessTest, VerticalAccelerationLimits) {
  const FlatnessParams p;
  CommandLimits l;
  l.accel_max_up_m_s2 = 2.0;
  l.accel_max_down_m_s2 = 1.5;
  LimitedCommand up = MapToAttitudeCommand(Eigen::Vector4d(0, 0, -5, 0), 0.0, 0, 0, 0, p, l);
  EXPECT_EQ(up.saturation, kSatAccelUp);
  EXPECT_NEAR(up.u_c_applied(2), -2.0, 1e-12);
  EXPECT_NEAR(up.command.thrust_N, p.mass_kg * (p.gravity_m_s2 + 2.0), 1e-12);
  LimitedCommand down = MapToAttitudeCommand(Eigen::Vector4d(0, 0, 5, 0), 0.0, 0, 0, 0, p, l);
  EXPECT_EQ(down.saturation, kSatAccelDown);
  EXPECT_NEAR(down.u_c_applied(2), 1.5, 1e-12);
}

TEST(FlatnessTest, ThrustLimits) {
  const FlatnessParams p;
  CommandLimits l = WideLimits();
  l.thrust_min_N = 5.0;
  l.thrust_max_N = 25.0;
  // Near free fall the vertical thrust is raised to thrust_min_N.
  LimitedCommand low = MapToAttitudeCommand(Eigen::Vector4d(0, 0, 9.5, 0), 0.0, 0, 0, 0, p, l);
  EXPECT_EQ(low.saturation, kSatThrustMin);
  EXPECT_NEAR(low.command.thrust_N, 5.0, 1e-12);
  // A hard climb is clipped to thrust_max_N.
  LimitedCommand high = MapToAttitudeCommand(Eigen::Vector4d(0, 0, -8, 0), 0.0, 0, 0, 0, p, l);
  EXPECT_EQ(high.saturation, kSatThrustMax);
  EXPECT_NEAR(high.command.thrust_N, 25.0, 1e-12);
  // A hover with a large horizontal demand keeps its vertical thrust and gives up
  // horizontal thrust to stay within thrust_max_N.
  LimitedCommand side = MapToAttitudeCommand(Eigen::Vector4d(9, 0, 0, 0), 0.0, 0, 0, 0, p, l);
  EXPECT_EQ(side.saturation, kSatThrustMax);
  EXPECT_NEAR(side.command.thrust_N, 25.0, 1e-9);
  EXPECT_NEAR(side.u_c_applied(2), 0.0, 1e-12);
  ExpectConsistent(side, 0.0, p);
}

TEST(FlatnessTest, TiltLimit) {
  const FlatnessParams p;
  CommandLimits l = WideLimits();
  l.max_tilt_rad = 0.2;
  for (double psi : {0.0, 1.0, -2.5}) {
    const LimitedCommand cmd = MapToAttitudeCommand(Eigen::Vector4d(4, -3, 0, 0), psi, 0, 0, 0, p, l);
    EXPECT_EQ(cmd.saturation, kSatTilt);
    EXPECT_NEAR(Tilt(cmd.command), 0.2, 1e-12);
    EXPECT_LE(std::abs(cmd.command.phi_rad), 0.2 + 1e-12);
    EXPECT_LE(std::abs(cmd.command.theta_rad), 0.2 + 1e-12);
    EXPECT_NEAR(cmd.u_c_applied(2), 0.0, 1e-12);  // altitude kept
    ExpectConsistent(cmd, psi, p);
  }
}

TEST(FlatnessTest, YawRateLimit) {
  const FlatnessParams p;
  CommandLimits l;
  l.yaw_rate_max_rad_s = 0.5;
  const LimitedCommand cmd = MapToAttitudeCommand(Eigen::Vector4d(0, 0, 0, -2.0), 0.0, 0.1, 0.1, 0.0, p, l);
  EXPECT_EQ(cmd.saturation, kSatYawRate);
  EXPECT_DOUBLE_EQ(cmd.command.r_rad_s, -0.5);
  EXPECT_NEAR(cmd.u_c_applied(3), HeadingRateFromBodyRates(0.1, 0.1, 0.0, -0.5), 1e-15);
}

// Returns the message of the std::invalid_argument Validate throws, or "".
std::string LimitsError(const CommandLimits& l, const FlatnessParams& p = FlatnessParams()) {
  try {
    Validate(l, p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FlatnessTest, ValidationNamesTheField) {
  CommandLimits l;
  EXPECT_EQ(LimitsError(l), "");
  l.max_tilt_rad = 1.6;
  EXPECT_NE(LimitsError(l).find("CommandLimits.max_tilt_rad"), std::string::npos);
  l = CommandLimits();
  l.thrust_max_N = 10.0;  // below m g = 19.62 N
  EXPECT_NE(LimitsError(l).find("CommandLimits.thrust_max_N"), std::string::npos);
  l = CommandLimits();
  l.thrust_min_N = 25.0;
  EXPECT_NE(LimitsError(l).find("CommandLimits.thrust_min_N"), std::string::npos);
  l = CommandLimits();
  l.yaw_rate_max_rad_s = std::nan("");
  EXPECT_NE(LimitsError(l).find("CommandLimits.yaw_rate_max_rad_s"), std::string::npos);
  l = CommandLimits();
  l.accel_max_up_m_s2 = 0.0;
  EXPECT_NE(LimitsError(l).find("CommandLimits.accel_max_up_m_s2"), std::string::npos);
  FlatnessParams p;
  p.mass_kg = -1.0;
  EXPECT_NE(LimitsError(CommandLimits(), p).find("FlatnessParams.mass_kg"), std::string::npos);
}

}  // namespace
}  // namespace hexsim::fsw
