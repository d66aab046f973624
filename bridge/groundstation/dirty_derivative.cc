#include "bridge/groundstation/dirty_derivative.h"

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::groundstation {

DirtyDerivative::DirtyDerivative(double cutoff_hz) : tau_s_(1.0 / (2.0 * kPi * cutoff_hz)) {
  HEXSIM_CHECK(cutoff_hz > 0.0);
}

const Eigen::Vector3d& DirtyDerivative::Update(double t_s, const Eigen::Vector3d& y,
                                               const Eigen::Vector3d* dy) {
  if (have_prev_ && t_s > t_prev_s_) {
    // Tustin discretisation of s / (tau s + 1).
    const double ts = t_s - t_prev_s_;
    const Eigen::Vector3d diff = dy != nullptr ? *dy : Eigen::Vector3d(y - y_prev_);
    d_ = (2.0 * tau_s_ - ts) / (2.0 * tau_s_ + ts) * d_ + 2.0 / (2.0 * tau_s_ + ts) * diff;
  }
  have_prev_ = true;
  t_prev_s_ = t_s;
  y_prev_ = y;
  return d_;
}

void DirtyDerivative::Reset() {
  have_prev_ = false;
  d_.setZero();
}

}  // namespace hexsim::groundstation
