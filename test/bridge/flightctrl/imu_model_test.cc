// Tests of the IMU model: noise statistics against the configured parameters (within
// the 99.9% confidence interval of the sample), biases, vibration, quantisation,
// saturation, the board filter and the FLU -> FRD conversion.
#include "bridge/flightctrl/imu_model.h"
#include "bridge/wire/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hexsim::flightctrl {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kZ999 = 3.29;  // two-sided 99.9% normal quantile
const Eigen::Vector3d kRestF(0.0, 0.0, -9.81);

// Everything off; tests switch on one error source at a time.
ImuParams Quiet() {
  ImuParams p = NoiseFreeImuParams();
  p.gyro_lowpass_hz = 0.0;
  p.acc_lowpass_hz = 0.0;
  return p;
}

struct Moments {
  double mean = 0.0;
  double var = 0.0;
};

Moments Stats(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= x.size();
  for (double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= (x.size() - 1);
  return m;
}

// Asserts the sample variance matches sigma^2 within the 99.9% interval (normal
// approximation of chi-square: var(s^2) = 2 sigma^4 / (n - 1)) and the mean is 0.
void ExpectNormal(const std::vector<double>& x, double sigma, const char* what) {
  const Moments m = Stats(x);
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(m.mean, 0.0, kZ999 * sigma / std::sqrt(n)) << what;
  EXPECT_NEAR(m.var / (sigma * sigma), 1.0, kZ999 * std::sqrt(2.0 / (n - 1.0))) << what;
}

TEST(ImuModelTest, GyroAndAccWhiteNoiseMatchDensity) {
  // GIVEN only white noise, at rest, sampled at 1 kHz.
  ImuParams p = Quiet();
  p.gyro_noise_density_rad_s_rt_hz = 0.01;
  p.acc_noise_density_m_s2_rt_hz = 0.02;
  ImuModel imu(p, 42);
  std::vector<double> gx, gz, ax, az;
  const sim::RotorArray off{};
  for (int i = 0; i < 100000; ++i) {
    const ImuReading& r = imu.Update(Eigen::Vector3d::Zero(), kRestF, off, kDt_s);
    gx.push_back(r.w_frd_rad_s.x());
    gz.push_back(r.w_frd_rad_s.z());
    ax.push_back(r.f_frd_m_s2.x());
    az.push_back(r.f_frd_m_s2.z() - kRestF.z());
  }
  // THEN each axis has std = density / sqrt(dt).
  ExpectNormal(gx, 0.01 / std::sqrt(kDt_s), "gyro x");
  ExpectNormal(gz, 0.01 / std::sqrt(kDt_s), "gyro z");
  ExpectNormal(ax, 0.02 / std::sqrt(kDt_s), "acc x");
  ExpectNormal(az, 0.02 / std::sqrt(kDt_s), "acc z");
}

TEST(ImuModelTest, BoardLowpassShrinksNoiseAsTheoryPredicts) {
  // GIVEN white gyro noise through the board's 100 Hz first-order filter.
  ImuParams p = Quiet();
  p.gyro_noise_density_rad_s_rt_hz = 0.01;
  p.gyro_lowpass_hz = 100.0;
  ImuModel imu(p, 7);
  std::vector<double> g;
  for (int i = 0; i < 200000; ++i) {
    g.push_back(imu.Update(Eigen::Vector3d::Zero(), kRestF, {}, kDt_s).w_frd_rad_s.y());
  }
  // THEN the output variance is sigma^2 a / (2 - a). The samples are correlated, so
  // the interval is widened by the effective-sample-size factor (1 + rho) / (1 - rho).
  const double a = 1.0 - std::exp(-2.0 * kPi * 100.0 * kDt_s);
  const double sigma_in = 0.01 / std::sqrt(kDt_s);
  const double sigma_out = sigma_in * std::sqrt(a / (2.0 - a));
  const double rho = 1.0 - a;
  const Moments m = Stats(g);
  const double n_eff = g.size() * (1.0 - rho * rho) / (1.0 + rho * rho);
  EXPECT_NEAR(m.var / (sigma_out * sigma_out), 1.0, kZ999 * std::sqrt(2.0 / n_eff));
}

TEST(ImuModelTest, BiasRandomWalkIncrementsMatchDensity) {
  // GIVEN only bias random walks.
  ImuParams p = Quiet();
  p.gyro_bias_random_walk_rad_s2_rt_hz = 1e-3;
  p.acc_bias_random_walk_m_s3_rt_hz = 4e-3;
  ImuModel imu(p, 11);
  std::vector<double> dg, da;
  Eigen::Vector3d g0 = imu.gyro_bias_rad_s(), a0 = imu.acc_bias_m_s2();
  for (int i = 0; i < 50000; ++i) {
    imu.Update(Eigen::Vector3d::Zero(), kRestF, {}, kDt_s);
    for (int k = 0; k < 3; ++k) {
      dg.push_back(imu.gyro_bias_rad_s()[k] - g0[k]);
      da.push_back(imu.acc_bias_m_s2()[k] - a0[k]);
    }
    g0 = imu.gyro_bias_rad_s();
    a0 = imu.acc_bias_m_s2();
  }
  // THEN each increment has std = density x sqrt(dt).
  ExpectNormal(dg, 1e-3 * std::sqrt(kDt_s), "gyro bias increments");
  ExpectNormal(da, 4e-3 * std::sqrt(kDt_s), "acc bias increments");
}

TEST(ImuModelTest, TurnOnBiasAcrossSeedsMatchesStd) {
  ImuParams p = Quiet();
  p.gyro_bias_turn_on_std_rad_s = 0.005;
  p.acc_bias_turn_on_std_m_s2 = 0.05;
  std::vector<double> g, a;
  for (uint64_t seed = 1; seed <= 4000; ++seed) {
    ImuModel imu(p, seed);
    g.push_back(imu.gyro_bias_rad_s().x());
    a.push_back(imu.acc_bias_m_s2().z());
  }
  ExpectNormal(g, 0.005, "gyro turn-on bias");
  ExpectNormal(a, 0.05, "acc turn-on bias");
}

TEST(ImuModelTest, TurnOnBiasShowsInTheReading) {
  ImuParams p = Quiet();
  p.gyro_bias_turn_on_std_rad_s = 0.01;
  ImuModel imu(p, 3);
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  const ImuReading& r = imu.Update(w, kRestF, {}, kDt_s);
  EXPECT_LT((r.w_frd_rad_s - (w + imu.gyro_bias_rad_s())).norm(), 1e-12);
  EXPECT_GT(imu.gyro_bias_rad_s().norm(), 0.0);
}

TEST(ImuModelTest, FixedAccBiasAddsToTheTurnOnDraw) {
  // GIVEN the same seed with and without a fixed accelerometer bias.
  ImuParams p = Quiet();
  p.acc_bias_turn_on_std_m_s2 = 0.05;
  ImuModel plain(p, 4);
  p.acc_bias_frd_m_s2 = Eigen::Vector3d(0.1, -0.2, 0.05);
  ImuModel biased(p, 4);
  // THEN the bias and the reading differ by exactly the fixed part.
  EXPECT_LT((biased.acc_bias_m_s2() - plain.acc_bias_m_s2() - p.acc_bias_frd_m_s2).norm(), 1e-12);
  const Eigen::Vector3d a = plain.Update(Eigen::Vector3d::Zero(), kRestF, {}, kDt_s).f_frd_m_s2;
  const Eigen::Vector3d b = biased.Update(Eigen::Vector3d::Zero(), kRestF, {}, kDt_s).f_frd_m_s2;
  EXPECT_LT((b - a - p.acc_bias_frd_m_s2).norm(), 1e-12);
  // AND a noise-free IMU keeps it (it is not a random error).
  EXPECT_EQ(NoiseFreeImuParams(p).acc_bias_frd_m_s2, p.acc_bias_frd_m_s2);
}

TEST(ImuModelTest, TiltedMountingTurnsGravityAndRatesIntoTheBoardAxes) {
  // GIVEN a board rolled by +0.02 rad and pitched by -0.03 rad on a level body at rest.
  ImuParams p = Quiet();
  p.mounting_rpy_rad = Eigen::Vector3d(0.02, -0.03, 0.0);
  ImuModel imu(p, 1);
  const ImuReading& r = imu.Update(Eigen::Vector3d::Zero(), kRestF, {}, kDt_s);
  // THEN the board reads gravity as a board rolled phi, pitched theta would (FRD:
  // f = -g (-sin theta, sin phi cos theta, cos phi cos theta)).
  const double phi = 0.02, theta = -0.03, g = 9.81;
  EXPECT_NEAR(r.f_frd_m_s2.x(), -g * -std::sin(theta), 1e-12);
  EXPECT_NEAR(r.f_frd_m_s2.y(), -g * std::sin(phi) * std::cos(theta), 1e-12);
  EXPECT_NEAR(r.f_frd_m_s2.z(), -g * std::cos(phi) * std::cos(theta), 1e-12);
  // AND a yaw offset of the board turns a body roll rate into its x and y gyros.
  ImuParams q = Quiet();
  q.mounting_rpy_rad = Eigen::Vector3d(0.0, 0.0, 0.1);
  ImuModel yawed(q, 1);
  const ImuReading& w = yawed.Update(Eigen::Vector3d(1.0, 0.0, 0.0), kRestF, {}, kDt_s);
  EXPECT_NEAR(w.w_frd_rad_s.x(), std::cos(0.1), 1e-12);
  EXPECT_NEAR(w.w_frd_rad_s.y(), -std::sin(0.1), 1e-12);
  EXPECT_NEAR(w.w_frd_rad_s.norm(), 1.0, 1e-12);
}

TEST(ImuModelTest, VibrationGrowsWithMotorSpeedSquared) {
  // GIVEN only vibration, motors at hover speed and at twice hover speed.
  ImuParams p = Quiet();
  p.acc_vibration_m_s2_per_unit2 = 1.5e-5;
  for (double omega : {0.0, 138.7, 277.4}) {
    ImuModel imu(p, 5);
    sim::RotorArray w;
    w.fill(omega);
    std::vector<double> ay;
    for (int i = 0; i < 50000; ++i) ay.push_back(imu.Update(Eigen::Vector3d::Zero(), kRestF, w, kDt_s).f_frd_m_s2.y());
    const double sigma = 1.5e-5 * omega * omega;
    if (omega == 0.0) {
      EXPECT_EQ(Stats(ay).var, 0.0);
    } else {
      ExpectNormal(ay, sigma, "vibration");
    }
  }
}

TEST(ImuModelTest, QuantisesToTheAdcStepAndSaturatesAtTheRange) {
  ImuParams p = Quiet();
  p.gyro_lsb_rad_s = 0.002;
  p.acc_lsb_m_s2 = 0.02;
  p.gyro_range_rad_s = 5.0;
  p.acc_range_m_s2 = 19.62;
  ImuModel imu(p, 1);
  const ImuReading& r = imu.Update(Eigen::Vector3d(0.0123, -7.0, 0.0), Eigen::Vector3d(0.033, 0.0, -30.0), {}, kDt_s);
  EXPECT_DOUBLE_EQ(r.w_frd_rad_s.x(), 0.012);
  EXPECT_DOUBLE_EQ(r.w_frd_rad_s.y(), -5.0);
  EXPECT_NEAR(r.f_frd_m_s2.x(), 0.04, 1e-12);
  EXPECT_NEAR(r.f_frd_m_s2.z(), -19.62, 1e-12);
}

TEST(ImuModelTest, LowpassStepResponseFollowsTheTimeConstant) {
  // GIVEN a 10 Hz accelerometer filter (tau = 15.9 ms) settled at 0.
  ImuParams p = Quiet();
  p.acc_lowpass_hz = 10.0;
  ImuModel imu(p, 1);
  imu.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {}, kDt_s);
  // WHEN a unit step is applied for 16 samples (one tau).
  double y = 0.0;
  for (int i = 0; i < 16; ++i) y = imu.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), {}, kDt_s).f_frd_m_s2.x();
  // THEN the output is 1 - exp(-t / tau), about 63%.
  const double tau_s = 1.0 / (2.0 * kPi * 10.0);
  EXPECT_NEAR(y, 1.0 - std::exp(-0.016 / tau_s), 1e-12);
  EXPECT_NEAR(y, 0.63, 0.01);
}

TEST(ImuModelTest, LowpassFollowsAChangedIntervalButNotItsRounding) {
  // GIVEN three quiet 10 Hz filters fed the same step: one at exactly 1 ms, one at 1 ms
  // with the rounding jitter of sim-time differences (1e-18 s), one at 2 ms
  ImuParams p = Quiet();
  p.acc_lowpass_hz = 10.0;
  ImuModel exact(p, 1), jittered(p, 1), slower(p, 1);
  for (ImuModel* imu : {&exact, &jittered, &slower}) {
    imu->Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {}, kDt_s);
  }
  double y_slower = 0.0;
  for (int i = 0; i < 16; ++i) {
    const Eigen::Vector3d step(1, 0, 0);
    const double jitter_s = (i % 2 == 0 ? 1.0 : -1.0) * 1e-18;
    const double y_exact = exact.Update(Eigen::Vector3d::Zero(), step, {}, kDt_s).f_frd_m_s2.x();
    const double y_jit = jittered.Update(Eigen::Vector3d::Zero(), step, {}, kDt_s + jitter_s).f_frd_m_s2.x();
    EXPECT_EQ(y_jit, y_exact) << "sample " << i;
    if (i < 8) y_slower = slower.Update(Eigen::Vector3d::Zero(), step, {}, 2.0 * kDt_s).f_frd_m_s2.x();
  }
  // THEN an interval twice as long filters as its own time constant says
  const double tau_s = 1.0 / (2.0 * kPi * 10.0);
  EXPECT_NEAR(y_slower, 1.0 - std::exp(-0.016 / tau_s), 1e-12);
}

TEST(ImuModelTest, SameSeedSameSamplesOtherSeedOtherSamples) {
  const ImuParams p;  // defaults: every error source on
  ImuModel a(p, 99), b(p, 99), c(p, 100);
  sim::RotorArray w;
  w.fill(140.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d ra = a.Update(Eigen::Vector3d::Zero(), kRestF, w, kDt_s).f_frd_m_s2;
    const Eigen::Vector3d rb = b.Update(Eigen::Vector3d::Zero(), kRestF, w, kDt_s).f_frd_m_s2;
    c.Update(Eigen::Vector3d::Zero(), kRestF, w, kDt_s);
    ASSERT_EQ(ra, rb);
  }
  EXPECT_NE(a.reading().f_frd_m_s2, c.reading().f_frd_m_s2);
}

TEST(ImuModelTest, RejectsNegativeOrNonFiniteParameters) {
  ImuParams p;
  p.acc_noise_density_m_s2_rt_hz = -1.0;
  try {
    ImuModel imu(p, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("acc_noise_density_m_s2_rt_hz"), std::string::npos);
  }
  p = ImuParams{};
  p.gyro_lowpass_hz = NAN;
  EXPECT_THROW(ImuModel(p, 1), std::invalid_argument);
  p = ImuParams{};
  p.mounting_rpy_rad[1] = 0.6;
  try {
    ImuModel imu(p, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mounting_rpy_rad[1]"), std::string::npos) << e.what();
  }
  p = ImuParams{};
  p.acc_bias_frd_m_s2[2] = INFINITY;
  EXPECT_THROW(ImuModel(p, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::flightctrl
