#include "sim/app/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "bridge/wire/constants.h"

namespace hexsim::app {
namespace {

// GIVEN a run directory whose estimate is truth plus a known offset and noise.
class MetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test process: ctest runs the tests of this file in parallel.
    dir_ = std::string(::testing::TempDir()) + "metrics_run_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir_);
    std::ofstream truth(dir_ + "/truth.csv");
    truth.precision(12);
    truth << "t_s,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad,u_m_s,v_m_s,w_m_s\n";
    for (int i = 0; i <= 2000; ++i) {
      const double t = i * 0.005;
      // psi crosses +pi -> -pi to exercise wrapping.
      double psi = std::fmod(3.0 + 0.05 * t + kPi, 2 * kPi) - kPi;
      truth << t << "," << 0.1 * t << ",0,-1," << 0 << ",0," << psi << ",0.1,0,0\n";
    }
    std::ofstream est(dir_ + "/estimate.csv");
    est.precision(12);
    est << "t_s,n_m,e_m,d_m,u_m_s,v_m_s,w_m_s,phi_rad,theta_rad,psi_rad\n";
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.02);
    for (int i = 0; i < 400; ++i) {
      const double t = 0.0123 + i * 0.025;
      double psi = std::fmod(3.0 + 0.05 * t + 0.01 + kPi, 2 * kPi) - kPi;
      est << t << "," << 0.1 * t + 0.05 + noise(rng) << ",0,-1,0.1,0,0,0,0," << psi << "\n";
    }
    std::ofstream ctl(dir_ + "/control.csv");
    ctl << "t_s,ref_n_m,ref_e_m,ref_d_m,ref_psi_rad,mode\n";
    for (int i = 0; i < 400; ++i) {
      const double t = 0.0123 + i * 0.025;
      ctl << t << "," << 0.1 * t - 0.2 << ",0,-1,3.0," << (i < 100 ? "takeoff" : "hover") << "\n";
    }
  }
  std::string dir_;
};

TEST_F(MetricsTest, EstimationErrorMatchesInjectedOffsetAndNoise) {
  // WHEN metrics are computed
  const nlohmann::json m = ComputeErrorMetrics(dir_, {});
  // THEN the north error has the injected mean and std, others are ~zero.
  EXPECT_NEAR(m["estimation"]["n"]["mean"].get<double>(), 0.05, 0.004);
  EXPECT_NEAR(m["estimation"]["n"]["std"].get<double>(), 0.02, 0.003);
  EXPECT_NEAR(m["estimation"]["e"]["rms"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(m["estimation"]["n"]["samples"].get<size_t>(), 400u);
  // psi error is 0.01 rad even across the wrap.
  EXPECT_NEAR(m["estimation"]["psi"]["mean"].get<double>(), 0.01, 1e-6);
  EXPECT_NEAR(m["estimation"]["psi"]["std"].get<double>(), 0.0, 1e-6);
}

TEST_F(MetricsTest, TrackingCountsOnlyTrackingModes) {
  const nlohmann::json m = ComputeErrorMetrics(dir_, {});
  EXPECT_EQ(m["tracking"]["n"]["samples"].get<size_t>(), 300u);
  EXPECT_NEAR(m["tracking"]["n"]["mean"].get<double>(), 0.2, 1e-9);
}

TEST_F(MetricsTest, EstimationCountsOnlyFlightModes) {
  MetricsOptions options;
  options.flight_modes = {"hover"};
  const nlohmann::json m = ComputeErrorMetrics(dir_, options);
  EXPECT_EQ(m["estimation"]["n"]["samples"].get<size_t>(), 300u);
}

TEST_F(MetricsTest, StartTimeExcludesTransient) {
  MetricsOptions options;
  options.start_s = 5.0;
  const nlohmann::json m = ComputeErrorMetrics(dir_, options);
  EXPECT_LT(m["estimation"]["n"]["samples"].get<size_t>(), 210u);
}

TEST_F(MetricsTest, EndTimeExcludesWhatFollows) {
  MetricsOptions all, window;
  window.start_s = 5.0;
  window.end_s = 6.0;
  const nlohmann::json a = ComputeErrorMetrics(dir_, all);
  const nlohmann::json w = ComputeErrorMetrics(dir_, window);
  const size_t in_window = w["estimation"]["n"]["samples"].get<size_t>();
  EXPECT_GT(in_window, 0u);
  EXPECT_LT(in_window, a["estimation"]["n"]["samples"].get<size_t>() / 5);
  EXPECT_LT(w["tracking"]["n"]["samples"].get<size_t>(), a["tracking"]["n"]["samples"].get<size_t>() / 5);
}

TEST(MetricsExpectTest, BoundsPassAndFail) {
  nlohmann::json m = {{"estimation", {{"n", {{"std", 0.03}}}}}, {"counts", {{"fused", 10}}}};
  EXPECT_TRUE(CheckExpectations(m, {{"estimation.n.std", 0.0, 0.05}}).empty());
  const auto failed = CheckExpectations(
      m, {{"estimation.n.std", 0.0, 0.02}, {"counts.fused", 20, 1e9}, {"nope.x", 0, 1}});
  ASSERT_EQ(failed.size(), 3u);
  EXPECT_NE(failed[0].find("estimation.n.std"), std::string::npos);
  EXPECT_NE(failed[2].find("no such metric"), std::string::npos);
}

TEST(ComputeStatsTest, EmptyInputFailsEveryBound) {
  const ErrorStats s = ComputeStats({});
  EXPECT_EQ(s.samples, 0u);
  EXPECT_TRUE(std::isnan(s.std));
  nlohmann::json m = {{"tracking", {{"n", {{"std", s.std}}}}}};
  EXPECT_EQ(CheckExpectations(m, {{"tracking.n.std", 0.0, 0.05}}).size(), 1u);
}

TEST(ComputeStatsTest, KnownValues) {
  const ErrorStats s = ComputeStats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(s.rms, std::sqrt(7.5), 1e-12);
}

}  // namespace
}  // namespace hexsim::app
