// Tests of fsw/control/min_jerk.cc: the quintic's boundary conditions and derivatives,
// the C2 speed profile, bad input.
#include "fsw/control/min_jerk.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

TEST(QuinticTest, MatchesRandomBoundaryStates) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0), dur(0.1, 20.0);
  for (int i = 0; i < 200; ++i) {
    const double x0 = u(rng), v0 = u(rng), a0 = u(rng), x1 = u(rng), v1 = u(rng), a1 = u(rng);
    const double T = dur(rng);
    const Quintic q(x0, v0, a0, x1, v1, a1, T);
    const ScalarSample s0 = q.At(0.0), s1 = q.At(T);
    const double tol = 1e-9 * (1.0 + std::abs(x0) + std::abs(x1) + (std::abs(v0) + std::abs(v1)) * T);
    ASSERT_NEAR(s0.x, x0, tol);
    ASSERT_NEAR(s0.dx, v0, tol);
    ASSERT_NEAR(s0.ddx, a0, tol);
    ASSERT_NEAR(s1.x, x1, tol);
    ASSERT_NEAR(s1.dx, v1, tol / T + 1e-12);
    ASSERT_NEAR(s1.ddx, a1, tol / (T * T) + 1e-9);
  }
}

TEST(QuinticTest, DerivativesMatchFiniteDifferences) {
  const Quintic q(0.2, -0.5, 1.0, 3.0, 0.4, -0.2, 4.0);
  const double h = 1e-5;
  for (double t = 0.1; t < 3.9; t += 0.1) {
    const ScalarSample m = q.At(t - h), c = q.At(t), p = q.At(t + h);
    EXPECT_NEAR((p.x - m.x) / (2 * h), c.dx, 1e-8);
    EXPECT_NEAR((p.dx - m.dx) / (2 * h), c.ddx, 1e-8);
    EXPECT_NEAR((p.ddx - m.ddx) / (2 * h), c.dddx, 1e-7);
  }
}

TEST(QuinticTest, ClampsOutsideItsInterval) {
  const Quintic q(1.0, 0.0, 0.0, 2.0, 0.5, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(q.At(-1.0).x, 1.0);
  EXPECT_NEAR(q.At(5.0).x, 2.0, 1e-12);
  EXPECT_NEAR(q.At(5.0).dx, 0.5, 1e-12);
  EXPECT_EQ(q.At(5.0).dddx, 0.0);
}

TEST(QuinticTest, RestToRestPeakRateIsTheBound) {
  const double distance = 2.0, rate = 0.4;
  const double T = RestToRestDuration(distance, rate);
  const Quintic q(0.0, 0.0, 0.0, distance, 0.0, 0.0, T);
  EXPECT_NEAR(q.At(0.5 * T).dx, rate, 1e-12);  // the peak is at the middle
  EXPECT_DOUBLE_EQ(RestToRestDuration(-distance, rate), T);
}

TEST(QuinticTest, RejectsBadInput) {
  EXPECT_THROW(Quintic(0, 0, 0, 1, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(Quintic(0, 0, 0, std::nan(""), 0, 0, 1.0), std::invalid_argument);
}

TEST(SpeedProfileTest, LongPathReachesPeakSpeedAndEnd) {
  const SpeedProfile p(10.0, 0.25, 0.25);
  EXPECT_DOUBLE_EQ(p.peak_speed_m_s(), 0.25);
  // Ramp 1.5 v / a = 1.5 s covering 0.1875 m each; cruise 9.625 m at 0.25 m/s.
  EXPECT_NEAR(p.duration_s(), 2 * 1.5 + 9.625 / 0.25, 1e-12);
  EXPECT_NEAR(p.At(p.duration_s()).x, 10.0, 1e-12);
  EXPECT_NEAR(p.At(0.5 * p.duration_s()).dx, 0.25, 1e-15);
  // Peak acceleration equals the bound, at the middle of the ramp.
  EXPECT_NEAR(p.At(0.75).ddx, 0.25, 1e-12);
  EXPECT_NEAR(p.At(p.duration_s() - 0.75).ddx, -0.25, 1e-12);
}

TEST(SpeedProfileTest, IsC2AtTheRampJoins) {
  const SpeedProfile p(3.0, 0.5, 0.4);
  const double ramp = 1.5 * 0.5 / 0.4;
  for (double t : {ramp, p.duration_s() - ramp}) {
    const ScalarSample l = p.At(t - 1e-9), r = p.At(t + 1e-9);
    EXPECT_NEAR(l.x, r.x, 1e-8);
    EXPECT_NEAR(l.dx, r.dx, 1e-8);
    EXPECT_NEAR(l.ddx, r.ddx, 1e-7);
  }
  for (double t : {0.0, p.duration_s()}) {
    EXPECT_NEAR(p.At(t).dx, 0.0, 1e-15);
    EXPECT_NEAR(p.At(t).ddx, 0.0, 1e-12);
  }
}

TEST(SpeedProfileTest, ShortPathLowersPeakSpeed) {
  const SpeedProfile p(0.05, 0.25, 0.25);
  EXPECT_LT(p.peak_speed_m_s(), 0.25);
  EXPECT_NEAR(p.At(p.duration_s()).x, 0.05, 1e-12);
  EXPECT_NEAR(p.At(0.5 * p.duration_s()).dx, p.peak_speed_m_s(), 1e-12);
  double max_acc = 0.0;
  for (double t = 0.0; t <= p.duration_s(); t += 1e-3) max_acc = std::max(max_acc, std::abs(p.At(t).ddx));
  EXPECT_LE(max_acc, 0.25 + 1e-9);
}

TEST(SpeedProfileTest, ZeroLengthIsAtRest) {
  const SpeedProfile p(0.0, 1.0, 1.0);
  EXPECT_EQ(p.duration_s(), 0.0);
  EXPECT_EQ(p.At(1.0).x, 0.0);
}

TEST(SpeedProfileTest, RejectsBadInput) {
  EXPECT_THROW(SpeedProfile(-1.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SpeedProfile(1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SpeedProfile(1.0, 1.0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::fsw
