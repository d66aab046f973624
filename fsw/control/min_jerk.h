// One-dimensional building blocks of the trajectories: the minimum-jerk quintic between
// two boundary states and a C2 speed profile along a path of given length.
#pragma once

namespace hexsim::fsw {

/// A scalar and its first three time derivatives at one instant.
struct ScalarSample {
  double x = 0.0;    ///< value
  double dx = 0.0;   ///< first derivative
  double ddx = 0.0;  ///< second derivative
  double dddx = 0.0; ///< third derivative
};

/// The minimum-jerk motion on [0, T]: the quintic polynomial that matches value, rate
/// and acceleration at both ends.
class Quintic {
 public:
  /// Builds the quintic from the start state (x0, v0, a0) to the end state (x1, v1, a1)
  /// over `duration_s`; throws hexsim::InputError when a value is not finite or
  /// duration_s is not > 0.
  Quintic(double x0, double v0, double a0, double x1, double v1, double a1,
          double duration_s);

  /// Returns the sample at `t_s`, with t_s clamped to [0, duration_s()] (so outside the
  /// interval the end state is returned with its rate and acceleration, and zero jerk).
  ScalarSample At(double t_s) const;
  /// Returns T.
  double duration_s() const { return duration_s_; }

 private:
  double c_[6];  // coefficients of t^0 .. t^5
  double duration_s_;
};

/// Returns the duration of a rest-to-rest quintic that moves `distance` with peak rate
/// `max_rate`: 1.875 |distance| / max_rate (the quintic's peak rate is 15/8 of its mean).
/// Precondition (checked, aborts): max_rate > 0.
double RestToRestDuration(double distance, double max_rate);

/// Arc length s(t) along a path of length L: rises from rest with a smooth ramp (the
/// speed follows v (3 x^2 - 2 x^3), x = t / T_ramp, so the acceleration is continuous and
/// peaks at max_accel), cruises at the peak speed and ramps down to rest at s = L. When
/// L is too short to reach max_speed, the peak speed is lowered so the two ramps meet.
class SpeedProfile {
 public:
  /// Builds the profile; throws hexsim::InputError when a value is not finite,
  /// length_m < 0, or max_speed_m_s or max_accel_m_s2 is not > 0.
  SpeedProfile(double length_m, double max_speed_m_s, double max_accel_m_s2);

  /// Returns s and its derivatives at `t_s`, clamped to [0, duration_s()] (at rest outside).
  ScalarSample At(double t_s) const;
  /// Returns the total time of the profile (0 for a zero length).
  double duration_s() const { return 2.0 * ramp_s_ + cruise_s_; }
  /// Returns the speed reached on the cruise segment (<= max_speed_m_s).
  double peak_speed_m_s() const { return peak_speed_m_s_; }
  /// Returns the path length L.
  double length_m() const { return length_m_; }

 private:
  ScalarSample RampUp(double t_s) const;

  double length_m_;
  double peak_speed_m_s_;
  double ramp_s_;
  double cruise_s_;
};

}  // namespace hexsim::fsw
