// Tests sim/environment.cc: the seeded Gauss-Markov gusts and the ground-effect gain.
#include "sim/environment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace hexsim::sim {
namespace {

TEST(Environment, OffByDefaultGivesTheConstantWind) {
  EnvironmentOptions o;
  o.wind_world_m_s = Eigen::Vector3d(1.0, -0.5, 0.0);
  Environment env(o, 0.001);
  for (int k = 0; k < 100; ++k) env.Advance();
  EXPECT_EQ(env.wind_world_m_s(), o.wind_world_m_s);
}

TEST(Environment, GustStdAndCorrelationMatchTheOptions) {
  // GIVEN sigma = 0.5 m/s, tau = 0.2 s at dt = 10 ms, WHEN run for 20,000 tau,
  // THEN the sample std is sigma and the lag-tau autocorrelation exp(-1), within the
  // sampling error of ~20,000 independent stretches (a few percent).
  EnvironmentOptions o;
  o.gust_std_m_s = 0.5;
  o.gust_tau_s = 0.2;
  o.seed = 7;
  const double dt = 0.01;
  Environment env(o, dt);
  const int n = 400000;
  const int lag = 20;
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) {
    env.Advance();
    x[k] = env.wind_world_m_s().x();
  }
  double sum = 0.0, sum2 = 0.0, cross = 0.0;
  for (int k = 0; k < n; ++k) {
    sum += x[k];
    sum2 += x[k] * x[k];
    if (k + lag < n) cross += x[k] * x[k + lag];
  }
  const double var = sum2 / n - (sum / n) * (sum / n);
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.5 * 0.03);
  EXPECT_NEAR(cross / (n - lag) / var, std::exp(-1.0), 0.03);
}

TEST(Environment, SameSeedSameGustsResetRestarts) {
  EnvironmentOptions o;
  o.gust_std_m_s = 1.0;
  o.seed = 42;
  Environment a(o, 0.001), b(o, 0.001);
  for (int k = 0; k < 1000; ++k) {
    a.Advance();
    b.Advance();
  }
  EXPECT_EQ(a.wind_world_m_s(), b.wind_world_m_s());
  const Eigen::Vector3d after = a.wind_world_m_s();
  a.Reset();
  for (int k = 0; k < 1000; ++k) a.Advance();
  EXPECT_EQ(a.wind_world_m_s(), after);
  o.seed = 43;
  Environment c(o, 0.001);
  for (int k = 0; k < 1000; ++k) c.Advance();
  EXPECT_NE(c.wind_world_m_s(), after);
}

TEST(Environment, BadOptionsAreRejectedByName) {
  EnvironmentOptions o;
  o.gust_std_m_s = -1.0;
  try {
    Environment env(o, 0.001);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gust_std_m_s"), std::string::npos) << e.what();
  }
  o = EnvironmentOptions{};
  o.gust_tau_s = 0.0;
  EXPECT_THROW(ValidateEnvironment(o), std::invalid_argument);
  o = EnvironmentOptions{};
  o.wind_world_m_s.x() = std::nan("");
  EXPECT_THROW(ValidateEnvironment(o), std::invalid_argument);
}

TEST(GroundEffectGain, CheesemanBennettValuesAndLimits) {
  const double R = 0.127;
  EXPECT_NEAR(GroundEffectGain(R, R), 1.0 / (1.0 - 1.0 / 16.0), 1e-12);
  EXPECT_NEAR(GroundEffectGain(0.0, R), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(GroundEffectGain(-1.0, R), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(GroundEffectGain(100.0, R), 1.0, 1e-6);
  EXPECT_GT(GroundEffectGain(0.2, R), GroundEffectGain(0.3, R));
}

}  // namespace
}  // namespace hexsim::sim
