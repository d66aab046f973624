#include "bridge/wire/time_sync.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bridge/wire/check.h"

namespace hexsim::wire::gs {
namespace {

// A scripted link: vehicle clock = true time, GS clock = true time + offset + drift * t,
// one-way delays from `draw_delay`, turnaround 1 ms at the Ground Station.
template <typename DelayFn>
TimeSyncExchange Exchange(double t_s, double offset_s, double drift_ppm, DelayFn&& draw_delay) {
  const auto gs_us = [&](double t) {
    return static_cast<int64_t>(std::llround((t + offset_s + drift_ppm * 1e-6 * t) * 1e6));
  };
  const double up = draw_delay();
  const double turnaround = 0.001;
  const double down = draw_delay();
  TimeSyncExchange x;
  x.t1_vehicle_us = static_cast<int64_t>(std::llround(t_s * 1e6));
  x.t2_gs_us = gs_us(t_s + up);
  x.t3_gs_us = gs_us(t_s + up + turnaround);
  x.t4_vehicle_us = static_cast<int64_t>(std::llround((t_s + up + turnaround + down) * 1e6));
  return x;
}

// The report's link: mean 0.19 s, std 0.06 s, truncated at 0 (by redrawing).
struct ReportDelay {
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.19, 0.06};
  double operator()() {
    for (;;) {
      const double d = normal(rng);
      if (d >= 0.0) return d;
    }
  }
};

TEST(TimeSyncTest, ExactWithSymmetricFixedDelays) {
  TimeSyncEstimator est;
  EXPECT_FALSE(est.valid());
  EXPECT_TRUE(std::isinf(est.OffsetStdAt(0)));
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(est.AddExchange(Exchange(1.0 + i, -0.75, 0.0, [] { return 0.05; })));
  }
  ASSERT_TRUE(est.valid());
  EXPECT_NEAR(est.estimate().offset_s, -0.75, 2e-6);
  EXPECT_NEAR(est.OffsetAt(30'000'000), -0.75, 2e-6);
  EXPECT_EQ(est.GsToVehicleUs(10'000'000), 10'750'000);
  EXPECT_EQ(est.VehicleToGsUs(10'750'000), 10'000'000);
  EXPECT_NEAR(est.estimate().min_round_trip_s, 0.1, 2e-6);
}

// A 250 ms offset recovered within 5 ms after 300 exchanges under the
// default link delays, with an uncertainty that covers the error. With iid Gaussian
// one-way delays no estimator beats sigma / sqrt(2 n) = 0.06 / sqrt(600) = 2.45 ms, so
// 5 ms is about a 2-sigma bound: the next test checks the rate over 100 seeds.
TEST(TimeSyncTest, Recovers250msOffsetUnderReportDelays) {
  TimeSyncEstimator est;
  ReportDelay delay{std::mt19937_64(1)};
  for (int i = 0; i < 300; ++i) {
    est.AddExchange(Exchange(0.5 * i, 0.25, 5.0, delay));
  }
  ASSERT_TRUE(est.valid());
  const int64_t now_us = est.estimate().t_ref_vehicle_us;
  const double truth = 0.25 + 5e-6 * now_us * 1e-6;
  const double error = est.OffsetAt(now_us) - truth;
  EXPECT_LT(std::fabs(error), 0.005);
  const double sigma = est.OffsetStdAt(now_us);
  EXPECT_GT(sigma, 0.0005);
  EXPECT_LT(sigma, 0.005);
  EXPECT_LT(std::fabs(error), 3 * sigma);
  EXPECT_EQ(est.estimate().exchanges, 300U);
  EXPECT_GT(est.estimate().used, 200U);
}

// Over many seeds the reported sigma is honest: the normalised error has RMS near 1.
TEST(TimeSyncTest, ReportedUncertaintyIsCalibrated) {
  double sum_z2 = 0, sum_e2 = 0;
  int within_5ms = 0;
  const int runs = 100;
  for (int seed = 0; seed < runs; ++seed) {
    TimeSyncEstimator est;
    ReportDelay delay{std::mt19937_64(1000 + seed)};
    for (int i = 0; i < 300; ++i) est.AddExchange(Exchange(0.5 * i, 0.25, 0.0, delay));
    const int64_t now_us = est.estimate().t_ref_vehicle_us;
    const double e = est.OffsetAt(now_us) - 0.25;
    sum_e2 += e * e;
    sum_z2 += (e / est.OffsetStdAt(now_us)) * (e / est.OffsetStdAt(now_us));
    within_5ms += std::fabs(e) < 0.005 ? 1 : 0;
  }
  const double rms_z = std::sqrt(sum_z2 / runs);
  EXPECT_GT(rms_z, 0.7);
  EXPECT_LT(rms_z, 1.3);
  EXPECT_LT(std::sqrt(sum_e2 / runs), 0.003);
  EXPECT_GE(within_5ms, 90);
}

// Queueing spikes (long one-way delays on some exchanges) are rejected by the
// round-trip filter instead of dragging the offset.
TEST(TimeSyncTest, RobustToAsymmetricQueueingSpikes) {
  TimeSyncEstimator est;
  std::mt19937_64 rng(9);
  std::exponential_distribution<double> jitter(1.0 / 0.005);
  std::bernoulli_distribution spike(0.15);
  for (int i = 0; i < 300; ++i) {
    // Up link clean, down link sometimes queued by 0.3-0.8 s (asymmetric).
    int call = 0;
    auto d = [&] {
      const double base = 0.02 + jitter(rng);
      const bool down = (call++ % 2) == 1;
      if (down && spike(rng)) return base + 0.3 + 0.5 * std::uniform_real_distribution<double>()(rng);
      return base;
    };
    est.AddExchange(Exchange(0.5 * i, 0.25, 0.0, d));
  }
  const int64_t now_us = est.estimate().t_ref_vehicle_us;
  EXPECT_NEAR(est.OffsetAt(now_us), 0.25, 0.002);
  EXPECT_LT(est.OffsetStdAt(now_us), 0.002);
}

TEST(TimeSyncTest, FollowsDriftOverALongFlight) {
  TimeSyncParams params;
  params.drift_prior_std_ppm = 100;
  TimeSyncEstimator est(params);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> small(0.01, 0.001);
  auto d = [&] { return std::max(0.0, small(rng)); };
  for (int i = 0; i < 600; ++i) est.AddExchange(Exchange(1.0 * i, -0.1, 50.0, d));
  EXPECT_NEAR(est.estimate().drift_ppm, 50.0, 5.0);
  const int64_t now_us = est.estimate().t_ref_vehicle_us;
  EXPECT_NEAR(est.OffsetAt(now_us), -0.1 + 50e-6 * now_us * 1e-6, 2e-4);
  // Uncertainty grows when extrapolating away from the exchanges.
  EXPECT_GT(est.OffsetStdAt(now_us + 600'000'000), est.OffsetStdAt(now_us));
  // Mapping a GS stamp to vehicle time and back is consistent.
  const int64_t stamp = 700'000'000;
  EXPECT_NEAR(static_cast<double>(est.VehicleToGsUs(est.GsToVehicleUs(stamp))),
              static_cast<double>(stamp), 2.0);
}

TEST(TimeSyncTest, InconsistentExchangesAreRefused) {
  TimeSyncEstimator est;
  EXPECT_FALSE(est.AddExchange({100, 50, 40, 200}));          // t3 < t2
  EXPECT_FALSE(est.AddExchange({100, 50, 60, 90}));           // t4 < t1
  EXPECT_FALSE(est.AddExchange({100, 0, 500, 200}));          // negative round trip
  EXPECT_FALSE(est.AddExchange({0, 0, 0, 6'000'000}));        // round trip > 5 s
  EXPECT_EQ(est.rejected(), 4U);
  EXPECT_EQ(est.estimate().exchanges, 0U);
  EXPECT_TRUE(est.AddReply({100, 150, 160}, 220));
  EXPECT_EQ(est.estimate().exchanges, 1U);
  EXPECT_FALSE(est.valid());
}

// GIVEN replies whose times are the extremes of int64 (a hostile or broken sender)
// WHEN added THEN each is refused and counted before any subtraction (no signed
// overflow; the UBSan build would abort on one) and the estimate is untouched.
TEST(TimeSyncTest, TimesAtTheExtremesOfInt64AreRefusedWithoutOverflow) {
  TimeSyncEstimator est;
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  EXPECT_FALSE(est.AddReply({0, kMin, kMax}, 10));
  EXPECT_FALSE(est.AddReply({kMin, 0, 0}, kMax));
  EXPECT_FALSE(est.AddExchange({kMax, 0, 0, kMax}));
  EXPECT_FALSE(est.AddExchange({0, 0, TimeSyncParams{}.max_abs_time_us + 1, 10}));
  EXPECT_EQ(est.rejected(), 4U);
  EXPECT_EQ(est.estimate().exchanges, 0U);
  TimeSyncParams bad;
  bad.max_abs_time_us = 0;
  EXPECT_THROW(TimeSyncEstimator{bad}, InputError);
}

// The Ground Station clock is set forward by 0.25 s in the middle of a flight (the
// report's delays): the estimate follows within a few exchanges instead of averaging
// the step away over the 512-exchange window.
TEST(TimeSyncTest, AClockStepRestartsTheWindowWithinAFewExchanges) {
  TimeSyncEstimator est;
  ReportDelay delay{std::mt19937_64(21)};
  for (int i = 0; i < 300; ++i) est.AddExchange(Exchange(0.5 * i, 0.1, 0.0, delay));
  ASSERT_NEAR(est.OffsetAt(est.estimate().t_ref_vehicle_us), 0.1, 0.01);
  EXPECT_EQ(est.clock_steps(), 0u);
  int exchanges_after = 0;
  for (int i = 300; i < 320; ++i, ++exchanges_after) {
    est.AddExchange(Exchange(0.5 * i, 0.35, 0.0, delay));
    if (est.clock_steps() > 0) break;
  }
  EXPECT_EQ(est.clock_steps(), 1u);
  EXPECT_LE(exchanges_after + 1, 6);  // a step of about 4 scatters (0.25 s against 0.06 s)
  EXPECT_TRUE(est.valid());
  for (int i = 320; i < 340; ++i) est.AddExchange(Exchange(0.5 * i, 0.35, 0.0, delay));
  EXPECT_NEAR(est.OffsetAt(est.estimate().t_ref_vehicle_us), 0.35, 0.02);
  EXPECT_EQ(est.clock_steps(), 1u);

  // Switched off, the same step is still mostly the old offset 20 exchanges later.
  TimeSyncParams off;
  off.step_cusum_threshold = 0.0;
  TimeSyncEstimator slow(off);
  ReportDelay same{std::mt19937_64(21)};
  for (int i = 0; i < 340; ++i) slow.AddExchange(Exchange(0.5 * i, i < 300 ? 0.1 : 0.35, 0.0, same));
  EXPECT_LT(slow.OffsetAt(slow.estimate().t_ref_vehicle_us), 0.2);
}

// No false steps: 20,000 exchanges over the report's link, ten seeds, offset and drift
// constant.
TEST(TimeSyncTest, NoClockStepIsSeenWhereThereIsNone) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    TimeSyncEstimator est;
    ReportDelay delay{std::mt19937_64(seed)};
    for (int i = 0; i < 2000; ++i) est.AddExchange(Exchange(0.5 * i, -0.4, 10.0, delay));
    EXPECT_EQ(est.clock_steps(), 0u) << "seed " << seed;
  }
}

TEST(TimeSyncTest, BadParametersNameTheField) {
  TimeSyncParams p;
  p.keep_fraction = 0.0;
  try {
    TimeSyncEstimator est(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("keep_fraction"), std::string::npos);
  }
  p = TimeSyncParams{};
  p.window_size = 3;
  EXPECT_THROW(TimeSyncEstimator{p}, std::invalid_argument);
  p = TimeSyncParams{};
  p.step_cusum_threshold = -1.0;
  EXPECT_THROW(TimeSyncEstimator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::wire::gs
