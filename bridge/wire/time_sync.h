// Vehicle-side estimate of the Ground Station clock, from NTP-style time-sync
// exchanges; it replaces the report's hand-set `Time_Bias_millsec` (Section III-C).
//
// One exchange: the vehicle sends a request at t1 (vehicle clock), the Ground Station
// receives it at t2 and replies at t3 (its clock), the vehicle receives the reply at
// t4. With offset theta = gs - vehicle, each exchange gives
//   theta_i = ((t2 - t1) + (t3 - t4)) / 2,   round trip delta_i = (t4 - t1) - (t3 - t2),
// and the true offset lies within theta_i +- delta_i / 2 whatever the asymmetry.
//
// Model: gs(t) = t + offset + drift * (t - t_ref), t in vehicle time. The estimator
// keeps the last `window_size` exchanges, discards those whose round trip is an
// outlier (queueing, retransmission: they carry the largest asymmetry), and fits offset and
// drift by weighted least squares with a Gaussian prior on the drift (so a short
// window does not turn delay noise into drift). Its uncertainty is the fit's standard
// error at the requested time, from the scatter of the kept exchanges.
//
// Clock steps: each new exchange's residual against the current fit, in units of the
// fit's scatter (clipped at 4 so that one delayed reply weighs little), feeds a
// two-sided CUSUM test (Page) with slack 0.5. When either sum passes
// `step_cusum_threshold` the Ground Station clock has been set: the window restarts
// from the latest exchanges of that run (at most 4), instead of averaging the step away
// over minutes, and the test rests until the window holds min_exchanges again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "bridge/wire/gs_packet.h"

namespace hexsim::wire::gs {

/// Parameters of the offset estimator.
struct TimeSyncParams {
  size_t window_size = 512;          ///< exchanges kept (most recent)
  size_t min_exchanges = 8;          ///< exchanges needed before valid() turns true
  /// Fraction of the window, by shortest round trip, kept at most for the fit.
  /// 1 keeps all that pass the outlier test below (best for Gaussian delays, where
  /// the round trip says nothing about the asymmetry); smaller values suit links
  /// with heavy-tailed queueing.
  double keep_fraction = 1.0;
  /// Exchanges whose round trip exceeds median + this many robust standard
  /// deviations (1.4826 x median absolute deviation) of the window are rejected.
  double round_trip_outlier_sigmas = 3.0;
  double max_round_trip_s = 5.0;     ///< exchanges with a longer round trip are refused
  /// Prior standard deviation of the drift [parts per million]; 0 fits no drift.
  double drift_prior_std_ppm = 20.0;
  /// CUSUM threshold [fit-scatter units] of the clock-step test; 0: never restart. At 12
  /// a false step is expected about once in 10^5 exchanges; a step of 2.5 scatters is
  /// found after about 7.
  double step_cusum_threshold = 12.0;
  /// |t| of each of t1..t4 [us] an exchange may have; beyond it the exchange is refused
  /// before any arithmetic, so that no difference of the four overflows int64 (about
  /// 3170 years, as PacketLimits::max_abs_time_us).
  int64_t max_abs_time_us = 100'000'000'000'000'000;
};

/// One completed exchange, all in microseconds.
struct TimeSyncExchange {
  int64_t t1_vehicle_us = 0;  ///< request sent, vehicle clock
  int64_t t2_gs_us = 0;       ///< request received, GS clock
  int64_t t3_gs_us = 0;       ///< reply sent, GS clock
  int64_t t4_vehicle_us = 0;  ///< reply received, vehicle clock
};

/// Snapshot of the estimate.
struct ClockOffsetEstimate {
  bool valid = false;           ///< enough exchanges
  double offset_s = 0.0;        ///< gs - vehicle at t_ref_vehicle_us [s]
  double drift_ppm = 0.0;       ///< d(offset)/dt [parts per million]
  double offset_std_s = 0.0;    ///< one-sigma uncertainty of offset_s [s]
  int64_t t_ref_vehicle_us = 0; ///< vehicle time of the latest exchange (its t4)
  size_t exchanges = 0;         ///< exchanges in the window
  size_t used = 0;              ///< exchanges kept for the fit
  double min_round_trip_s = 0;  ///< shortest round trip in the window [s]
};

/// Offset/drift estimator. Deterministic; no clock of its own.
class TimeSyncEstimator {
 public:
  /// Throws hexsim::InputError naming the field when `params` is out of range
  /// (window_size < min_exchanges, min_exchanges < 2, keep_fraction not in (0, 1],
  /// round_trip_outlier_sigmas <= 0, max_round_trip_s <= 0, drift_prior_std_ppm < 0,
  /// max_abs_time_us not in (0, 2^61]).
  explicit TimeSyncEstimator(const TimeSyncParams& params = {});

  /// Adds one exchange and refits. Returns false (and counts it in rejected())
  /// when it is inconsistent: a time beyond +-max_abs_time_us (checked first, so
  /// t2 = INT64_MIN, t3 = INT64_MAX is refused without overflow), t4 < t1, t3 < t2, t4
  /// earlier than the previous accepted exchange's t4, a negative round trip, or one
  /// longer than max_round_trip_s.
  bool AddExchange(const TimeSyncExchange& exchange);

  /// Convenience for the flight software: a reply packet received at `t4_vehicle_us`.
  bool AddReply(const TimeSyncReplyMsg& reply, int64_t t4_vehicle_us);

  /// True after min_exchanges accepted exchanges.
  bool valid() const { return estimate_.valid; }

  /// Estimated offset gs - vehicle [s] at vehicle time `t_vehicle_us`; 0 until valid.
  double OffsetAt(int64_t t_vehicle_us) const;

  /// One-sigma uncertainty [s] of OffsetAt(t_vehicle_us) (grows away from the
  /// exchanges through the drift uncertainty); infinity until valid.
  double OffsetStdAt(int64_t t_vehicle_us) const;

  /// Maps a Ground Station stamp to vehicle time [us] (inverse of the model);
  /// returns the stamp unchanged until valid.
  int64_t GsToVehicleUs(int64_t stamp_gs_us) const;

  /// Maps vehicle time to the Ground Station clock [us]; unchanged until valid.
  int64_t VehicleToGsUs(int64_t t_vehicle_us) const;

  /// The current estimate.
  const ClockOffsetEstimate& estimate() const { return estimate_; }

  /// Exchanges refused by AddExchange.
  uint64_t rejected() const { return rejected_; }

  /// Clock steps detected (window restarts).
  uint64_t clock_steps() const { return clock_steps_; }

 private:
  struct Sample {
    double t_s;        // vehicle time of the exchange midpoint, relative to t0_us_
    double offset_s;   // theta_i
    double delta_s;    // round trip
  };
  void Refit();

  TimeSyncParams params_;
  std::deque<Sample> window_;
  int64_t t0_us_ = 0;          // time origin of the fit (first exchange's t1)
  bool have_t0_ = false;
  ClockOffsetEstimate estimate_;
  // Fit in relative time: offset(t) = a + b (t - t_ref); covariance of (a, b).
  double t_ref_s_ = 0.0;
  double a_ = 0.0, b_ = 0.0;
  double caa_ = 0.0, cab_ = 0.0, cbb_ = 0.0;
  uint64_t rejected_ = 0;
  // Clock-step test: the two sums and the exchanges since each last left zero.
  double cusum_up_ = 0.0, cusum_down_ = 0.0;
  size_t run_up_ = 0, run_down_ = 0;
  double scatter_s_ = 0.0;        // residual standard deviation of the last fit
  double round_trip_limit_s_ = 0.0;  // round trips above this were left out of it
  bool restarted_ = false;        // the window restarted at a clock step
  uint64_t clock_steps_ = 0;
};

}  // namespace hexsim::wire::gs
