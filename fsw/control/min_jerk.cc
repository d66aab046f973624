#include "fsw/control/min_jerk.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"

namespace hexsim::fsw {

Quintic::Quintic(double x0, double v0, double a0, double x1, double v1, double a1,
                 double duration_s)
    : duration_s_(duration_s) {
  for (double value : {x0, v0, a0, x1, v1, a1}) RequireFinite(value, "Quintic: boundary values");
  RequireFinitePositive(duration_s, "Quintic: duration_s");
  // Coefficients in normalised time tau = t / T: the start state fixes the first three,
  // the end state (position, rate, acceleration residuals) the last three.
  const double T = duration_s;
  const double h = x1 - x0 - v0 * T - 0.5 * a0 * T * T;
  const double dv = (v1 - v0 - a0 * T) * T;
  const double da = (a1 - a0) * T * T;
  c_[0] = x0;
  c_[1] = v0 * T;
  c_[2] = 0.5 * a0 * T * T;
  c_[3] = 10.0 * h - 4.0 * dv + 0.5 * da;
  c_[4] = -15.0 * h + 7.0 * dv - da;
  c_[5] = 6.0 * h - 3.0 * dv + 0.5 * da;
}

ScalarSample Quintic::At(double t_s) const {
  const double T = duration_s_;
  const double tau = std::clamp(t_s / T, 0.0, 1.0);
  const double* c = c_;
  ScalarSample s;
  s.x = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
  s.dx = (c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))) / T;
  s.ddx = (2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]))) / (T * T);
  // Outside [0, T] the end state is held with its rate, but no jerk.
  const bool inside = t_s >= 0.0 && t_s <= T;
  s.dddx = inside ? (6 * c[3] + tau * (24 * c[4] + tau * 60 * c[5])) / (T * T * T) : 0.0;
  return s;
}

double RestToRestDuration(double distance, double max_rate) {
  HEXSIM_CHECK(max_rate > 0.0);
  return 1.875 * std::abs(distance) / max_rate;
}

SpeedProfile::SpeedProfile(double length_m, double max_speed_m_s, double max_accel_m_s2)
    : length_m_(length_m) {
  RequireFiniteNonNegative(length_m, "SpeedProfile: length_m");
  RequireFinitePositive(max_speed_m_s, "SpeedProfile: max_speed_m_s");
  RequireFinitePositive(max_accel_m_s2, "SpeedProfile: max_accel_m_s2");
  // A ramp to speed v with speed v (3x^2 - 2x^3) peaks in acceleration at 1.5 v / T_ramp
  // and covers v T_ramp / 2; lower v when the two ramps would overlap.
  double v = max_speed_m_s;
  if (v * (1.5 * v / max_accel_m_s2) > length_m) v = std::sqrt(length_m * max_accel_m_s2 / 1.5);
  peak_speed_m_s_ = v;
  ramp_s_ = v > 0.0 ? 1.5 * v / max_accel_m_s2 : 0.0;
  cruise_s_ = v > 0.0 ? std::max(0.0, (length_m - v * ramp_s_) / v) : 0.0;
}

ScalarSample SpeedProfile::RampUp(double t_s) const {
  const double v = peak_speed_m_s_;
  const double T = ramp_s_;
  const double x = t_s / T;
  ScalarSample s;
  s.x = v * T * (x * x * x - 0.5 * x * x * x * x);
  s.dx = v * (3.0 * x * x - 2.0 * x * x * x);
  s.ddx = v / T * (6.0 * x - 6.0 * x * x);
  s.dddx = v / (T * T) * (6.0 - 12.0 * x);
  return s;
}

ScalarSample SpeedProfile::At(double t_s) const {
  const double total = duration_s();
  ScalarSample s;
  if (total <= 0.0 || t_s <= 0.0) return s;
  if (t_s >= total) {
    s.x = length_m_;
    return s;
  }
  // Ramp up, cruise, then the ramp up mirrored in time to come to rest at length_m.
  if (t_s < ramp_s_) return RampUp(t_s);
  if (t_s <= ramp_s_ + cruise_s_) {
    s.x = 0.5 * peak_speed_m_s_ * ramp_s_ + peak_speed_m_s_ * (t_s - ramp_s_);
    s.dx = peak_speed_m_s_;
    return s;
  }
  const ScalarSample m = RampUp(total - t_s);
  s.x = length_m_ - m.x;
  s.dx = m.dx;
  s.ddx = -m.ddx;
  s.dddx = m.dddx;
  return s;
}

}  // namespace hexsim::fsw
