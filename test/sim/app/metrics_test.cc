#include "sim/app/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

// GIVEN a run directory whose estimate is truth plus a known offset and noise.
class MetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test process: ctest runs the tests of this file in parallel.
    dir_ = scratch::Dir("metrics_run");
    std::filesystem::create_directories(dir_);
    std::filesystem::remove(dir_ + "/fsw_clock.json");  // hexfsw's logs are on sim time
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

TEST_F(MetricsTest, NeesIsTheErrorOnTheFiltersOwnVariances) {
  // GIVEN an estimate whose n error is 0.05 + N(0, 0.02) with P_n = 0.02^2 and no e, d,
  // u, v, w error
  std::ofstream est(dir_ + "/estimate.csv");
  est.precision(12);
  est << "t_s,n_m,e_m,d_m,u_m_s,v_m_s,w_m_s,phi_rad,theta_rad,psi_rad,P_n,P_e,P_d,P_u,P_v,P_w\n";
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  double expected_sum = 0.0;
  int expected_inside = 0;
  for (int i = 0; i < 400; ++i) {
    const double t = 0.0123 + i * 0.025;
    const double e = 0.05 + noise(rng);
    const double nees = e * e / 4e-4;
    expected_sum += nees;
    expected_inside += (nees >= 0.2158 && nees <= 9.3484) ? 1 : 0;
    const double psi = std::fmod(3.0 + 0.05 * t + kPi, 2 * kPi) - kPi;
    est << t << "," << 0.1 * t + e << ",0,-1,0.1,0,0,0,0," << psi << ",0.0004,1,1,1,1,1\n";
  }
  est.close();
  // WHEN metrics are computed
  const nlohmann::json m = ComputeErrorMetrics(dir_, {});
  // THEN the position NEES is the mean of e^2 / P_n (about (0.05^2 + 0.02^2) / 0.02^2 =
  // 7.25: an overconfident filter) with the fraction of rows inside chi2(3)'s 95 %
  // interval, and the velocity NEES is 0
  EXPECT_NEAR(m["nees"]["position"]["mean"].get<double>(), expected_sum / 400, 1e-6);
  EXPECT_NEAR(m["nees"]["position"]["mean"].get<double>(), 7.25, 0.8);
  EXPECT_NEAR(m["nees"]["position"]["in_95"].get<double>(), expected_inside / 400.0, 1e-12);
  EXPECT_EQ(m["nees"]["position"]["samples"].get<size_t>(), 400u);
  EXPECT_NEAR(m["nees"]["velocity"]["mean"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(m["nees"]["velocity"]["in_95"].get<double>(), 0.0);
}

TEST_F(MetricsTest, NoVarianceColumnsNoNees) {
  EXPECT_FALSE(ComputeErrorMetrics(dir_, {}).contains("nees"));
}

TEST_F(MetricsTest, TouchdownFromTruthClimbIdleAndHeight) {
  // GIVEN a truth that starts on the floor at d = -0.2, rises 1 m, comes down to the
  // floor at t = 10 s, bounces 8 mm up at 10.2 s, lands again at 10.4 s and cuts its motors
  // at 10.5 s
  std::ofstream truth(dir_ + "/truth.csv");
  truth << "t_s,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad,u_m_s,v_m_s,w_m_s,omega_des_1,"
           "omega_des_2,omega_des_3,omega_des_4,omega_des_5,omega_des_6\n";
  for (int i = 0; i <= 1200; ++i) {
    const double t = i * 0.01;
    double d = -0.2;
    if (t > 1.0 && t < 10.0) d = -0.2 - std::sin(kPi * (t - 1.0) / 9.0);
    if (t > 10.1 && t < 10.3) d = -0.208;
    const double omega = t > 0.9 && t < 10.5 ? 140.0 : 8.0;
    truth << t << ",0,0," << d << ",0,0,0,0,0,0";
    for (int k = 0; k < 6; ++k) truth << "," << omega;
    truth << "\n";
  }
  truth.close();
  // WHEN metrics are computed
  const nlohmann::json m = ComputeErrorMetrics(dir_, {});
  // THEN the contact is at 10 s, the climb 8 mm, idle 0.5 s later at the floor
  ASSERT_TRUE(m.contains("touchdown"));
  EXPECT_NEAR(m["touchdown"]["contact_s"].get<double>(), 10.0, 0.011);
  EXPECT_NEAR(m["touchdown"]["climb_after_contact_m"].get<double>(), 0.008, 1e-9);
  EXPECT_NEAR(m["touchdown"]["idle_after_contact_s"].get<double>(), 0.5, 0.011);
  EXPECT_NEAR(m["touchdown"]["height_at_idle_m"].get<double>(), 0.0, 1e-9);
}

TEST_F(MetricsTest, NoFlightNoTouchdown) {
  EXPECT_FALSE(ComputeErrorMetrics(dir_, {}).contains("touchdown"));
}

TEST_F(MetricsTest, TrackingCountsOnlyTrackingModes) {
  const nlohmann::json m = ComputeErrorMetrics(dir_, {});
  EXPECT_EQ(m["tracking"]["n"]["samples"].get<size_t>(), 300u);
  EXPECT_NEAR(m["tracking"]["n"]["mean"].get<double>(), 0.2, 1e-9);
}

TEST_F(MetricsTest, PositionErrorLengthIsTheRootOfTheAxesMeanSquares) {
  // GIVEN the reference 0.2 m behind in n and, here, 0.1 m off in e on the hover rows
  std::ofstream ctl(dir_ + "/control.csv");
  ctl << "t_s,ref_n_m,ref_e_m,ref_d_m,ref_psi_rad,mode\n";
  for (int i = 0; i < 400; ++i) {
    const double t = 0.0123 + i * 0.025;
    ctl << t << "," << 0.1 * t - 0.2 << "," << (i % 2 ? 0.1 : -0.1) << ",-1,3.0," << (i < 100 ? "takeoff" : "hover") << "\n";
  }
  ctl.close();
  // WHEN the metrics are computed THEN the length's rms is sqrt(0.2^2 + 0.1^2) on the same rows
  const nlohmann::json m = ComputeErrorMetrics(dir_, {});
  const auto rms = [&m](const char* axis) { return m["tracking"][axis]["rms"].get<double>(); };
  EXPECT_EQ(m["tracking"]["position"]["samples"].get<size_t>(), 300u);
  EXPECT_NEAR(rms("position"), std::sqrt(0.2 * 0.2 + 0.1 * 0.1), 1e-9);
  EXPECT_NEAR(rms("position"), std::sqrt(rms("n") * rms("n") + rms("e") * rms("e") + rms("d") * rms("d")), 1e-12);
}

TEST_F(MetricsTest, MaxTiltIsTheLargestAngleFromLevelInTheWindow) {
  // GIVEN roll 0.02 t and pitch -0.01 t (t to 10 s) in truth
  std::ofstream truth(dir_ + "/truth.csv");
  truth.precision(12);
  truth << "t_s,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad,u_m_s,v_m_s,w_m_s\n";
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 0.005;
    truth << t << "," << 0.1 * t << ",0,-1," << 0.02 * t << "," << -0.01 * t << ",3.0,0.1,0,0\n";
  }
  truth.close();
  // WHEN the window ends at 5 s THEN the tilt is the one at 5 s, acos(cos 0.1 cos 0.05)
  MetricsOptions options;
  options.end_s = 5.0;
  const nlohmann::json m = ComputeErrorMetrics(dir_, options);
  EXPECT_NEAR(m["attitude"]["max_tilt_rad"].get<double>(), std::acos(std::cos(0.1) * std::cos(0.05)), 1e-12);
  // AND over the whole flight, the one at 10 s
  EXPECT_NEAR(ComputeErrorMetrics(dir_, {})["attitude"]["max_tilt_rad"].get<double>(),
              std::acos(std::cos(0.2) * std::cos(0.1)), 1e-12);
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

// Adds `offset_s` to the first column (t_s) of every data row of the CSV at `path`.
void ShiftTimes(const std::string& path, double offset_s) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::ostringstream out;
  out.precision(15);
  out << header << "\n";
  while (std::getline(in, line)) {
    const size_t comma = line.find(',');
    out << std::stod(line.substr(0, comma)) + offset_s << line.substr(comma) << "\n";
  }
  in.close();
  std::ofstream(path) << out.str();
}

TEST_F(MetricsTest, FlightSoftwareTimesAreMappedOntoSimTimeByTheRunsFswClock) {
  // GIVEN the metrics of the run with hexfsw's logs on sim time, over [2, 8] s
  MetricsOptions options;
  options.start_s = 2.0;
  options.end_s = 8.0;
  const nlohmann::json sim_clock = ComputeErrorMetrics(dir_, options);
  ASSERT_GT(sim_clock["estimation"]["n"]["samples"].get<size_t>(), 200u);
  // WHEN the same logs are stamped by a monotonic clock that read 19630.4567 s at sim
  // time 0, and the run directory says so
  const double fsw_time_at_sim_zero_s = 19630.4567;
  ShiftTimes(dir_ + "/estimate.csv", fsw_time_at_sim_zero_s);
  ShiftTimes(dir_ + "/control.csv", fsw_time_at_sim_zero_s);
  const nlohmann::json unmapped = ComputeErrorMetrics(dir_, options);
  WriteFswClock(dir_, fsw_time_at_sim_zero_s);
  EXPECT_DOUBLE_EQ(FswTimeAtSimZero_s(dir_), fsw_time_at_sim_zero_s);
  const nlohmann::json monotonic = ComputeErrorMetrics(dir_, options);
  // THEN every statistic is that of the sim-clock logs, within the logs' rounding
  const nlohmann::json expected = sim_clock.flatten();
  const nlohmann::json got = monotonic.flatten();
  for (auto it = expected.begin(); it != expected.end(); ++it) {
    ASSERT_TRUE(got.contains(it.key())) << it.key();
    if (it.value().is_number()) {
      EXPECT_NEAR(got[it.key()].get<double>(), it.value().get<double>(), 1e-8) << it.key();
    } else {
      EXPECT_EQ(got[it.key()], it.value()) << it.key();
    }
  }
  EXPECT_EQ(got.size(), expected.size());
  // ... while without the run's record no row overlaps truth.csv's time: no statistic
  EXPECT_EQ(unmapped["estimation"]["n"]["samples"].get<size_t>(), 0u);
  EXPECT_EQ(unmapped["tracking"]["n"]["samples"].get<size_t>(), 0u);
}

TEST(FswClockTest, NoRecordIsTheSimClockAndABadOneIsAnInputErrorNamingTheFile) {
  const std::string dir = scratch::Dir("fsw_clock");
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir + "/fsw_clock.json");
  EXPECT_EQ(FswTimeAtSimZero_s(dir), 0.0);
  for (const char* text : {"", "{\"fsw_time_at_sim_zero_s\": \"soon\"}", "[1.5]", "{\"t\": 1}"}) {
    std::ofstream(dir + "/fsw_clock.json") << text;
    try {
      FswTimeAtSimZero_s(dir);
      ADD_FAILURE() << "no error for '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(dir + "/fsw_clock.json"), std::string::npos) << e.what();
    }
  }
}

TEST(MetricsExpectTest, EachBoundGetsItsValueAndVerdict) {
  // GIVEN metrics with a std, a count and a boolean
  const nlohmann::json m = {{"estimation", {{"n", {{"std", 0.03}}}}},
                            {"counts", {{"fused", 10}}},
                            {"final", {{"upright", true}}}};
  // WHEN four bounds are evaluated: one holds, two are violated, one names no metric
  const std::vector<ExpectResult> r = EvaluateExpectations(
      m, {{"estimation.n.std", 0.0, 0.05}, {"estimation.n.std", 0.0, 0.02},
          {"counts.fused", 20, 1e9}, {"nope.x", 0, 1}, {"final.upright", 1, 1}});
  // THEN each has its value and verdict, and the failures name metric, value and bounds
  ASSERT_EQ(r.size(), 5u);
  EXPECT_TRUE(r[0].pass);
  EXPECT_EQ(r[0].value, 0.03);
  EXPECT_EQ(r[0].failure, "");
  EXPECT_FALSE(r[1].pass);
  EXPECT_EQ(r[1].failure, "estimation.n.std = 0.03 outside [0, 0.02]");
  EXPECT_EQ(r[2].value, 10.0);
  EXPECT_EQ(r[2].failure, "counts.fused = 10 outside [20, 1e+09]");
  EXPECT_FALSE(r[3].pass);
  EXPECT_TRUE(std::isnan(r[3].value));
  EXPECT_EQ(r[3].failure, "nope.x: no such metric");
  EXPECT_TRUE(r[4].pass);  // a boolean counts as 1
}

TEST(MetricsExpectTest, TheVerdictIsAddedToTheMetricsTheBoundsSaw) {
  // GIVEN metrics and two bounds, one of which fails
  nlohmann::json m = {{"tracking", {{"n", {{"std", 0.04}}}}}};
  // WHEN the verdict is added
  AddExpectVerdict({{"tracking.n.std", 0.0, 0.05}, {"tracking.e.std", 0.0, 0.05}}, &m);
  // THEN "expect" lists both bounds with value and pass (an absent value is null),
  // "failed" the one failure, and "pass" is false
  ASSERT_EQ(m["expect"].size(), 2u);
  EXPECT_EQ(m["expect"][0]["metric"], "tracking.n.std");
  EXPECT_EQ(m["expect"][0]["min"], 0.0);
  EXPECT_EQ(m["expect"][0]["max"], 0.05);
  EXPECT_EQ(m["expect"][0]["value"], 0.04);
  EXPECT_EQ(m["expect"][0]["pass"], true);
  EXPECT_EQ(m["expect"][1]["pass"], false);
  EXPECT_EQ(m["expect"][1].dump(),
            R"({"max":0.05,"metric":"tracking.e.std","min":0.0,"pass":false,"value":null})");
  EXPECT_EQ(m["failed"], nlohmann::json::array({"tracking.e.std: no such metric"}));
  EXPECT_EQ(m["pass"], false);
}

TEST(MetricsExpectTest, NoBoundsPass) {
  nlohmann::json m = nlohmann::json::object();
  AddExpectVerdict({}, &m);
  EXPECT_EQ(m["expect"], nlohmann::json::array());
  EXPECT_EQ(m["failed"], nlohmann::json::array());
  EXPECT_EQ(m["pass"], true);
}

// A file in the test's temporary directory with `text` in it.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = scratch::Path("metrics_test", name);
  std::ofstream(path) << text;
  return path;
}

TEST(RunCountsTest, CameraRowsAreCountedByStatusWithTheUsualOnesAlwaysThere) {
  // GIVEN a camera.csv with three fused rows, one gated and one "no_clock"
  const std::string path = WriteTemp("camera.csv",
                                     "t_s,seq,status\n1,1,fused\n2,2,fused\n3,3,gated\n"
                                     "4,4,no_clock\n5,5,fused\n");
  // WHEN they are counted
  const nlohmann::json counts = CountCameraStatuses(path);
  // THEN each status has its count and the usual ones missing here are 0
  EXPECT_EQ(counts, nlohmann::json({{"camera_fused", 3}, {"camera_gated", 1},
                                    {"camera_stale", 0}, {"camera_duplicate", 0},
                                    {"camera_no_clock", 1}, {"camera_gated_streak", 1}}));
}

TEST(RunCountsTest, TheMostGatedRowsBetweenFusedOnesIsTheGatedStreak) {
  // Two gated, a fused one, then three gated, a stale one (not a fused one) and a gated.
  const std::string path = WriteTemp("camera_streak.csv",
                                     "t_s,seq,status\n1,1,gated\n2,2,gated\n3,3,fused\n"
                                     "4,4,gated\n5,5,gated\n6,6,gated\n7,7,stale\n8,8,gated\n");
  EXPECT_EQ(CountCameraStatuses(path)["camera_gated_streak"], 4);
}

TEST(RunCountsTest, ACameraFileWithoutRowsCountsZeroAndAMissingOneIsAnInputError) {
  const nlohmann::json counts =
      CountCameraStatuses(WriteTemp("camera_empty.csv", "t_s,seq,status\n"));
  EXPECT_EQ(counts["camera_fused"], 0);
  EXPECT_EQ(counts["camera_gated_streak"], 0);
  EXPECT_EQ(counts.size(), 5u);
  try {
    CountCameraStatuses("/nonexistent/camera.csv");
    FAIL() << "expected an input error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/camera.csv"), std::string::npos) << e.what();
  }
}

TEST(RunCountsTest, HexfswCountersComeFromItsLastStatsLine) {
  // GIVEN an events.log with two stats lines and other lines around them
  const std::string path = WriteTemp(
      "events.log",
      "0.000000 INFO config: loaded x.yaml\n"
      "10.000000 INFO stats: D=400 cam_fused=90\n"
      "15.000000 INFO flight: landed, motors to idle\n"
      "20.000000 INFO stats: D=800 cam_fused=185 gs_offset_s=0.250000 note=abc bare\n"
      "20.100000 INFO hexfsw: stopped by signal Terminated\n");
  // WHEN its counters are read
  const nlohmann::json counters = ReadFswCounters(path);
  // THEN they are the numbers of the last stats line, prefixed; text values are skipped
  EXPECT_EQ(counters, nlohmann::json({{"fsw_D", 800.0}, {"fsw_cam_fused", 185.0},
                                      {"fsw_gs_offset_s", 0.25}}));
}

TEST(RunCountsTest, NoStatsLineOrNoFileGivesNoCounters) {
  EXPECT_EQ(ReadFswCounters(WriteTemp("events_nostats.log", "0.000000 INFO a: b\n")),
            nlohmann::json::object());
  EXPECT_EQ(ReadFswCounters("/nonexistent/events.log"), nlohmann::json::object());
}

TEST(ComputeStatsTest, EmptyInputFailsEveryBound) {
  const ErrorStats s = ComputeStats({});
  EXPECT_EQ(s.samples, 0u);
  EXPECT_TRUE(std::isnan(s.std));
  nlohmann::json m = {{"tracking", {{"n", {{"std", s.std}}}}}};
  EXPECT_FALSE(EvaluateExpectations(m, {{"tracking.n.std", 0.0, 0.05}})[0].pass);
}

TEST(ComputeStatsTest, KnownValues) {
  const ErrorStats s = ComputeStats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(s.rms, std::sqrt(7.5), 1e-12);
}

}  // namespace
}  // namespace hexsim::app
