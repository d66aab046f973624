#include "bridge/groundstation/cortex.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bridge/wire/constants.h"
#include "test/bridge/groundstation/test_truth.h"

namespace hexsim::groundstation {
namespace {

constexpr double kTol = 1e-12;

sim::TruthState MujocoTruth(const Eigen::Vector3d& p_world, const Eigen::Quaterniond& q) {
  sim::TruthState t;
  t.p_world_m = p_world;
  t.q_world_flu = q;
  return t;
}

Eigen::Quaterniond AboutAxis(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}

TEST(CortexTest, LevelPoseAtAKnownPlace) {
  sim::TruthState t = MujocoTruth({1.0, 2.0, 3.0}, Eigen::Quaterniond::Identity());
  t.t_s = 4.5;
  t.v_flu_m_s = {0.5, 0.25, -0.125};
  t.w_flu_rad_s = {0.1, 0.2, 0.3};
  const CortexSample s = ToNed(t);
  EXPECT_EQ(s.t_s, 4.5);
  // World x north, y west, z up -> n = x, e = -y, d = -z.
  EXPECT_NEAR(s.p_ned_m[0], 1.0, kTol);
  EXPECT_NEAR(s.p_ned_m[1], -2.0, kTol);
  EXPECT_NEAR(s.p_ned_m[2], -3.0, kTol);
  EXPECT_NEAR(s.euler_rad.norm(), 0.0, kTol);
  // FLU -> FRD.
  EXPECT_NEAR(s.v_frd_m_s[1], -0.25, kTol);
  EXPECT_NEAR(s.v_frd_m_s[2], 0.125, kTol);
  EXPECT_NEAR(s.w_frd_rad_s[0], 0.1, kTol);
  EXPECT_NEAR(s.w_frd_rad_s[1], -0.2, kTol);
  EXPECT_NEAR(s.w_frd_rad_s[2], -0.3, kTol);
}

// Turning left (counter-clockwise seen from above, about world +z) is a negative
// heading change in NED; nose up is positive theta; right side down is positive phi.
TEST(CortexTest, ElementaryRotationsGiveTheReportsAngles) {
  CortexSample s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(0.5, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(s.euler_rad[2], -0.5, kTol);
  EXPECT_NEAR(s.euler_rad[0], 0.0, kTol);
  EXPECT_NEAR(s.euler_rad[1], 0.0, kTol);
  // Body FLU +y (left) rotation by +a drops the nose.
  s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(0.2, Eigen::Vector3d::UnitY())));
  EXPECT_NEAR(s.euler_rad[1], -0.2, kTol);
  // Body FLU +x rotation by +a lifts the left side: right side down.
  s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(0.3, Eigen::Vector3d::UnitX())));
  EXPECT_NEAR(s.euler_rad[0], 0.3, kTol);
}

TEST(CortexTest, HeadingWrapsToMinusPiPlusPi) {
  const double deg = kPi / 180.0;
  // Yaw left by 179 deg is heading -179 deg; yaw right by 179 deg is +179 deg.
  CortexSample s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(179 * deg, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(s.euler_rad[2], -179 * deg, 1e-12);
  s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(-179 * deg, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(s.euler_rad[2], 179 * deg, 1e-12);
  // Yaw by 181 deg left is heading +179 deg (past the wrap).
  s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(181 * deg, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(s.euler_rad[2], 179 * deg, 1e-12);
  // Facing south exactly: psi = -pi, never +pi.
  for (double a : {kPi, -kPi, 3 * kPi}) {
    s = ToNed(MujocoTruth({0, 0, 0}, AboutAxis(a, Eigen::Vector3d::UnitZ())));
    EXPECT_GE(s.euler_rad[2], -kPi);
    EXPECT_LT(s.euler_rad[2], kPi);
    EXPECT_NEAR(std::fabs(s.euler_rad[2]), kPi, 1e-12);
  }
  EXPECT_EQ(WrapPi(kPi), -kPi);
  EXPECT_NEAR(WrapPi(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(WrapPi(-0.1), -0.1, 1e-15);
}

TEST(CortexTest, CombinedEulerAnglesRoundTrip) {
  for (double phi : {-1.2, -0.3, 0.0, 0.4, 2.5}) {
    for (double theta : {-1.4, -0.2, 0.0, 0.7}) {
      for (double psi : {-3.1, -1.0, 0.0, 1.5, 3.1}) {
        const sim::TruthState t =
            testing::TruthFromNed(0.0, {1, 2, -3}, phi, theta, psi, {0.1, 0.2, 0.3});
        const CortexSample s = ToNed(t);
        EXPECT_NEAR(s.euler_rad[0], phi, 1e-9);
        EXPECT_NEAR(s.euler_rad[1], theta, 1e-9);
        EXPECT_NEAR(s.euler_rad[2], psi, 1e-9);
        EXPECT_NEAR((s.p_ned_m - Eigen::Vector3d(1, 2, -3)).norm(), 0.0, 1e-12);
        EXPECT_NEAR((s.v_frd_m_s - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.0, 1e-12);
      }
    }
  }
}

TEST(CortexTest, NoCorruptionByDefault) {
  CortexStage stage;
  const sim::TruthState t = testing::TruthFromNed(0.1, {1, 2, -3}, 0.1, 0.2, 0.3);
  const auto s = stage.Process(t);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->p_ned_m, ToNed(t).p_ned_m);
  EXPECT_EQ(s->euler_rad, ToNed(t).euler_rad);
}

TEST(CortexTest, JitterAndDropoutsMatchTheirParameters) {
  CortexParams p;
  p.position_jitter_std_m = 0.001;
  p.angle_jitter_std_rad = 0.002;
  p.dropout_probability = 0.05;
  p.seed = 3;
  CortexStage stage(p);
  const int n = 20000;
  double s2_pos = 0, s2_ang = 0;
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const sim::TruthState t = testing::TruthFromNed(i * 0.005, {1, 2, -3}, 0.1, 0.2, 0.3);
    const auto s = stage.Process(t);
    if (!s) continue;
    ++kept;
    s2_pos += (s->p_ned_m - Eigen::Vector3d(1, 2, -3)).squaredNorm();
    s2_ang += std::pow(s->euler_rad[2] - 0.3, 2);
  }
  const double pos_std = std::sqrt(s2_pos / (3.0 * kept));
  const double ang_std = std::sqrt(s2_ang / kept);
  EXPECT_NEAR(pos_std, 0.001, 2.576 * 0.001 / std::sqrt(2.0 * 3 * kept));
  EXPECT_NEAR(ang_std, 0.002, 2.576 * 0.002 / std::sqrt(2.0 * kept));
  const double rate = 1.0 - static_cast<double>(kept) / n;
  EXPECT_NEAR(rate, 0.05, 2.576 * std::sqrt(0.05 * 0.95 / n));
  EXPECT_EQ(stage.stats().dropped_random, static_cast<uint64_t>(n - kept));
}

TEST(CortexTest, ScheduledAndRandomOcclusions) {
  CortexParams p;
  p.dropout_rate_hz = 0.2;
  p.dropout_mean_s = 0.5;
  CortexStage stage(p);
  stage.ScheduleDropout(10.0, 1.0);
  int lost_in_window = 0, lost = 0;
  const int n = 200 * 1000;  // 1000 s at 200 Hz
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.005;
    const bool kept = stage.Process(testing::TruthFromNed(t, {0, 0, -1}, 0, 0, 0)).has_value();
    if (!kept) ++lost;
    if (!kept && t >= 10.0 && t < 11.0) ++lost_in_window;
  }
  EXPECT_EQ(lost_in_window, 200);
  // Renewal process: fraction lost = mean / (mean + 1 / rate) = 0.5 / 5.5.
  const double fraction = static_cast<double>(lost - 200) / n;
  EXPECT_NEAR(fraction, 0.5 / 5.5, 0.03);
  EXPECT_EQ(stage.stats().dropped_episode, static_cast<uint64_t>(lost));
}

TEST(CortexTest, BadParametersNameTheField) {
  CortexParams p;
  p.dropout_probability = 1.5;
  try {
    CortexStage stage(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CortexParams.dropout_probability"), std::string::npos);
  }
}

}  // namespace
}  // namespace hexsim::groundstation
