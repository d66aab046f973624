// The "dirty derivative" of Beard and McLain, Small Unmanned Aircraft (2011), the
// report's ref. [4]: the band-limited differentiator s / (tau s + 1) discretised with
// the trapezoidal (Tustin) rule. The report's Ground Station derived the body
// velocities from MoCap positions this way (Section III-C1).
#pragma once

#include <Eigen/Core>

namespace hexsim::groundstation {

/// Dirty derivative of a 3-vector signal sampled at possibly uneven intervals:
///   d[k] = (2 tau - Ts) / (2 tau + Ts) d[k-1] + 2 / (2 tau + Ts) (y[k] - y[k-1]),
/// tau = 1 / (2 pi cutoff_hz), Ts the interval since the previous sample.
class DirtyDerivative {
 public:
  /// Precondition (checked, aborts): cutoff_hz > 0.
  explicit DirtyDerivative(double cutoff_hz);

  /// Feeds the sample `y` at time `t_s` and returns the derivative estimate; the
  /// first sample (or one not later than the previous) returns the last estimate
  /// (zero at the start). `dy` is y[k] - y[k-1], supplied by the caller so that angles
  /// can be differenced with wrap-around; pass nullptr to use y - y_prev.
  const Eigen::Vector3d& Update(double t_s, const Eigen::Vector3d& y,
                                const Eigen::Vector3d* dy = nullptr);

  /// Forgets the history: the next sample starts from zero derivative.
  void Reset();

  /// Time constant tau [s].
  double tau_s() const { return tau_s_; }
  /// The last estimate.
  const Eigen::Vector3d& value() const { return d_; }

 private:
  double tau_s_;
  bool have_prev_ = false;
  double t_prev_s_ = 0.0;
  Eigen::Vector3d y_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_ = Eigen::Vector3d::Zero();
};

}  // namespace hexsim::groundstation
