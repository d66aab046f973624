#include "bridge/wire/time_sync.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bridge/wire/check.h"

namespace hexsim::wire::gs {
namespace {

constexpr double kUsPerS = 1e6;
// a - b in seconds, without overflow for any two stamps (exact as before when the
// difference fits in an int64).
double SecondsBetween(int64_t a_us, int64_t b_us) {
  int64_t difference_us = 0;
  if (!__builtin_sub_overflow(a_us, b_us, &difference_us)) return static_cast<double>(difference_us) / kUsPerS;
  return (static_cast<double>(a_us) - static_cast<double>(b_us)) / kUsPerS;
}

// base_us + offset_us rounded, saturated at the int64 range instead of overflowing.
int64_t AddSaturated(int64_t base_us, double offset_us) {
  constexpr double kLimit = 9.2233720368547758e18;  // 2^63
  const double rounded = std::round(offset_us);
  int64_t sum = 0;
  if (rounded > -kLimit && rounded < kLimit &&
      !__builtin_add_overflow(base_us, static_cast<int64_t>(rounded), &sum)) {
    return sum;
  }
  return static_cast<double>(base_us) + offset_us > 0 ? std::numeric_limits<int64_t>::max()
                                                      : std::numeric_limits<int64_t>::min();
}

}  // namespace

TimeSyncEstimator::TimeSyncEstimator(const TimeSyncParams& params) : params_(params) {
  if (params.min_exchanges < 2) {
    ThrowFieldError("TimeSyncParams.min_exchanges", "at least 2", params.min_exchanges);
  }
  if (params.window_size < params.min_exchanges) {
    ThrowFieldError("TimeSyncParams.window_size", ">= min_exchanges", params.window_size);
  }
  if (!(params.keep_fraction > 0.0 && params.keep_fraction <= 1.0)) {
    ThrowFieldError("TimeSyncParams.keep_fraction", "in (0, 1]", params.keep_fraction);
  }
  RequireFinitePositive(params.round_trip_outlier_sigmas, "TimeSyncParams.round_trip_outlier_sigmas");
  RequireFinitePositive(params.max_round_trip_s, "TimeSyncParams.max_round_trip_s");
  RequireFiniteNonNegative(params.drift_prior_std_ppm, "TimeSyncParams.drift_prior_std_ppm");
  RequireFiniteNonNegative(params.step_cusum_threshold, "TimeSyncParams.step_cusum_threshold");
  if (params.max_abs_time_us <= 0 || params.max_abs_time_us > (int64_t{1} << 61)) {
    ThrowFieldError("TimeSyncParams.max_abs_time_us", "in (0, 2^61]",
                    static_cast<double>(params.max_abs_time_us));
  }
}

// One exchange: consistency checks, then the NTP offset and round trip.
bool TimeSyncEstimator::AddExchange(const TimeSyncExchange& x) {
  // Range and order first (the vehicle clock never goes back: replies are taken in the
  // order they arrive). Within +-max_abs_time_us (at most 2^61, checked by the
  // constructor) every sum of four differences below fits in an int64, so t2 = INT64_MIN,
  // t3 = INT64_MAX is refused without overflow.
  const int64_t limit = params_.max_abs_time_us;
  const auto in_range = [limit](int64_t t_us) { return t_us >= -limit && t_us <= limit; };
  if (!in_range(x.t1_vehicle_us) || !in_range(x.t2_gs_us) || !in_range(x.t3_gs_us) || !in_range(x.t4_vehicle_us) ||
      x.t4_vehicle_us < x.t1_vehicle_us || x.t3_gs_us < x.t2_gs_us ||
      (have_t0_ && x.t4_vehicle_us < estimate_.t_ref_vehicle_us)) {
    ++rejected_;
    return false;
  }
  const int64_t round_trip_us = (x.t4_vehicle_us - x.t1_vehicle_us) - (x.t3_gs_us - x.t2_gs_us);
  if (round_trip_us < 0 || static_cast<double>(round_trip_us) > params_.max_round_trip_s * kUsPerS) {
    ++rejected_;
    return false;
  }
  if (!have_t0_) {
    t0_us_ = x.t1_vehicle_us;
    have_t0_ = true;
  }
  Sample s;
  // Midpoint of the exchange in vehicle time, relative to the fit origin.
  s.t_s = (0.5 * static_cast<double>(x.t1_vehicle_us - t0_us_) +
           0.5 * static_cast<double>(x.t4_vehicle_us - t0_us_)) / kUsPerS;
  s.offset_s = 0.5 * (static_cast<double>(x.t2_gs_us - x.t1_vehicle_us) +
                      static_cast<double>(x.t3_gs_us - x.t4_vehicle_us)) / kUsPerS;
  s.delta_s = static_cast<double>(round_trip_us) / kUsPerS;
  // Clock-step test on the residual against the fit so far (Page's CUSUM). Replies
  // whose round trip the fit leaves out as outliers do not count.
  size_t restart_from = 0;  // > 0: restart the window from this many latest exchanges
  if (params_.step_cusum_threshold > 0.0 && valid() && !restarted_ && scatter_s_ > 0.0 &&
      s.delta_s <= round_trip_limit_s_) {
    const int64_t t_mid_us = x.t1_vehicle_us + (x.t4_vehicle_us - x.t1_vehicle_us) / 2;
    const double sigma = std::hypot(scatter_s_, OffsetStdAt(t_mid_us));
    const double z = std::clamp((s.offset_s - OffsetAt(t_mid_us)) / sigma, -4.0, 4.0);
    constexpr double kSlack = 0.5;
    cusum_up_ = std::max(0.0, cusum_up_ + z - kSlack);
    cusum_down_ = std::max(0.0, cusum_down_ - z - kSlack);
    run_up_ = cusum_up_ > 0.0 ? run_up_ + 1 : 0;
    run_down_ = cusum_down_ > 0.0 ? run_down_ + 1 : 0;
    if (cusum_up_ > params_.step_cusum_threshold) restart_from = run_up_;
    if (cusum_down_ > params_.step_cusum_threshold) restart_from = run_down_;
  }
  window_.push_back(s);
  while (window_.size() > params_.window_size) window_.pop_front();
  if (restart_from > 0) {
    // The latest exchanges of the run are after the step; the run's first ones may be
    // noise from before it.
    constexpr size_t kKeep = 4;
    restart_from = std::min({std::max<size_t>(restart_from, 2), kKeep, window_.size()});
    window_.erase(window_.begin(), window_.end() - static_cast<std::ptrdiff_t>(restart_from));
    cusum_up_ = cusum_down_ = 0.0;
    run_up_ = run_down_ = 0;
    restarted_ = true;
    ++clock_steps_;
  }
  if (window_.size() >= params_.min_exchanges) restarted_ = false;
  estimate_.t_ref_vehicle_us = x.t4_vehicle_us;
  Refit();
  if (!(std::isfinite(a_) && std::isfinite(b_) && std::isfinite(caa_) && std::isfinite(cbb_))) {
    // Exchanges so far apart (or offsets so large) that the fit leaves double range:
    // start again from this exchange, as after a clock step.
    window_.erase(window_.begin(), window_.end() - 1);
    a_ = b_ = caa_ = cab_ = cbb_ = 0.0;
    restarted_ = true;
    ++clock_steps_;
    Refit();
  }
  return true;
}

bool TimeSyncEstimator::AddReply(const TimeSyncReplyMsg& reply, int64_t t4_vehicle_us) {
  return AddExchange({reply.t1_vehicle_us, reply.t2_gs_us, reply.t3_gs_us, t4_vehicle_us});
}

// Keep the short round trips, then fit offset + drift by least squares with a
// Gaussian prior on the drift; the noise variance comes from the residuals.
void TimeSyncEstimator::Refit() {
  const size_t n = window_.size();
  estimate_.exchanges = n;
  // After a clock step the exchanges that showed it are enough to go on with.
  estimate_.valid = n >= (restarted_ ? 2 : params_.min_exchanges);
  double min_delta = std::numeric_limits<double>::infinity();
  for (const Sample& s : window_) min_delta = std::min(min_delta, s.delta_s);
  estimate_.min_round_trip_s = min_delta;
  if (!estimate_.valid) return;

  // Round-trip threshold: the keep_fraction quantile of the window.
  std::vector<double> deltas;
  deltas.reserve(n);
  for (const Sample& s : window_) deltas.push_back(s.delta_s);
  const size_t keep = std::max<size_t>(
      2, static_cast<size_t>(std::ceil(params_.keep_fraction * static_cast<double>(n))));
  std::nth_element(deltas.begin(), deltas.begin() + (keep - 1), deltas.end());
  double threshold = deltas[keep - 1];
  // Outlier test: median + k robust sigmas (median absolute deviation).
  std::nth_element(deltas.begin(), deltas.begin() + n / 2, deltas.end());
  const double median = deltas[n / 2];
  for (double& d : deltas) d = std::fabs(d - median);
  std::nth_element(deltas.begin(), deltas.begin() + n / 2, deltas.end());
  const double robust_sigma = 1.4826 * deltas[n / 2];
  threshold = std::min(threshold, median + params_.round_trip_outlier_sigmas * robust_sigma);

  std::vector<const Sample*> kept;
  kept.reserve(n);
  for (const Sample& s : window_) {
    if (s.delta_s <= threshold) kept.push_back(&s);
  }
  const double m = static_cast<double>(kept.size());
  t_ref_s_ = static_cast<double>(estimate_.t_ref_vehicle_us - t0_us_) / kUsPerS;

  // Sums in time relative to t_ref, so `a` is the offset at the latest exchange.
  double sx = 0, sxx = 0, sy = 0, sxy = 0;
  for (const Sample* s : kept) {
    const double x = s->t_s - t_ref_s_;
    sx += x;
    sxx += x * x;
    sy += s->offset_s;
    sxy += x * s->offset_s;
  }
  const double mean_y = sy / m;
  double var = 0;
  for (const Sample* s : kept) var += (s->offset_s - mean_y) * (s->offset_s - mean_y);
  var = std::max(var / std::max(1.0, m - 1.0), 1e-18);

  const double prior_std = params_.drift_prior_std_ppm * 1e-6;
  if (prior_std == 0.0) {
    a_ = mean_y;
    b_ = 0.0;
    caa_ = var / m;
    cab_ = 0.0;
    cbb_ = 0.0;
  } else {
    // Two passes: the second uses the residual variance of the first fit.
    for (int pass = 0; pass < 2; ++pass) {
      const double info_aa = m / var;
      const double info_ab = sx / var;
      const double info_bb = sxx / var + 1.0 / (prior_std * prior_std);
      const double det = info_aa * info_bb - info_ab * info_ab;
      caa_ = info_bb / det;
      cab_ = -info_ab / det;
      cbb_ = info_aa / det;
      const double ra = sy / var, rb = sxy / var;
      a_ = caa_ * ra + cab_ * rb;
      b_ = cab_ * ra + cbb_ * rb;
      double ss = 0;
      for (const Sample* s : kept) {
        const double r = s->offset_s - (a_ + b_ * (s->t_s - t_ref_s_));
        ss += r * r;
      }
      var = std::max(ss / std::max(1.0, m - 2.0), 1e-18);
    }
  }
  scatter_s_ = std::sqrt(var);
  round_trip_limit_s_ = threshold;
  estimate_.offset_s = a_;
  estimate_.drift_ppm = b_ * 1e6;
  estimate_.offset_std_s = std::sqrt(caa_);
  estimate_.used = kept.size();
}

double TimeSyncEstimator::OffsetAt(int64_t t_vehicle_us) const {
  if (!valid()) return 0.0;
  const double x = SecondsBetween(t_vehicle_us, t0_us_) - t_ref_s_;
  return a_ + b_ * x;
}

double TimeSyncEstimator::OffsetStdAt(int64_t t_vehicle_us) const {
  if (!valid()) return std::numeric_limits<double>::infinity();
  const double x = SecondsBetween(t_vehicle_us, t0_us_) - t_ref_s_;
  return std::sqrt(std::max(0.0, caa_ + 2.0 * x * cab_ + x * x * cbb_));
}

// gs = t + a + b (t - t_ref) in relative seconds, solved for t.
int64_t TimeSyncEstimator::GsToVehicleUs(int64_t stamp_gs_us) const {
  if (!valid()) return stamp_gs_us;
  const double g = SecondsBetween(stamp_gs_us, t0_us_);
  const double t = (g - a_ + b_ * t_ref_s_) / (1.0 + b_);
  return AddSaturated(t0_us_, t * kUsPerS);
}

int64_t TimeSyncEstimator::VehicleToGsUs(int64_t t_vehicle_us) const {
  if (!valid()) return t_vehicle_us;
  return AddSaturated(t_vehicle_us, OffsetAt(t_vehicle_us) * kUsPerS);
}

}  // namespace hexsim::wire::gs
