#include "test/fsw/estimation/sensor_sim.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::fsw::testsupport {
namespace {

// The simulator generates rotor speeds directly, i.e. the setpoint motor model.
SensorSimParams WithSetpointMotors(SensorSimParams p) {
  p.model.motor_model = MotorModel::kSetpointIsSpeed;
  return p;
}

}  // namespace

SensorSim::SensorSim(const SensorSimParams& params, const StateVec& x0_truth)
    : params_(WithSetpointMotors(params)), model_(params_.model), rng_(params_.seed),
      x_(x0_truth), hover_thrust_scale_(x0_truth[kThrustScale]) {
  HEXSIM_CHECK(hover_thrust_scale_ > 0.0);
  MakeImuSample();
}

double SensorSim::NextImageTime() const {
  return params_.camera_phase_s + static_cast<double>(images_taken_) * params_.camera_period_s;
}

void SensorSim::MakeImuSample() {
  const EstimatorParams& m = params_.model;
  const double dt = params_.imu_period_s;
  const double noise = params_.noise ? 1.0 : 0.0;

  // The true input held over the next interval: smooth roll/pitch/yaw excitation and a
  // collective motor oscillation about hover.
  const double wa = 2.0 * kPi * params_.attitude_freq_hz;
  const double wm = 2.0 * kPi * params_.motor_freq_hz;
  // (roll and pitch integrate to zero-mean sinusoids, so the truth hovers about a point)
  rate_true_ << params_.attitude_amp_rad * wa * std::cos(wa * t_s_),
      params_.attitude_amp_rad * 0.7 * wa * std::cos(0.7 * wa * t_s_),
      params_.yaw_rate_amp_rad_s * std::sin(0.5 * wa * t_s_);
  // Hover speed of the true vehicle: its thrust per omega^2 is s k_F with its initial s.
  const double omega_hover =
      std::sqrt(m.mass_kg * m.gravity_m_s2 / (6.0 * hover_thrust_scale_ * m.k_F_N_per_unit2));
  omega_true_.setConstant(omega_hover + params_.motor_amp_units * std::sin(wm * t_s_));

  // Measured input: held-input noise of variance G / dt gives B G B^T dt per interval.
  imu_.t_s = t_s_;
  for (int i = 0; i < 3; ++i) {
    imu_.w_body_rad_s[i] = rate_true_[i] + x_[kBx + i] +
                           noise * std::sqrt(m.G_diag_psd[i] / dt) * normal_(rng_);
  }
  for (int i = 0; i < 6; ++i) {
    imu_.motors[i] = omega_true_[i] + noise * std::sqrt(m.G_diag_psd[3 + i] / dt) * normal_(rng_);
  }

  // Accelerometers from the filter's own measurement model plus R_acc noise.
  Eigen::Vector3d f_true;
  if (m.accel_model == AccelModel::kRotorDrag) {
    const double s = omega_true_.sum();
    f_true << -m.lambda1_x_N_per_unit_m_s / m.mass_kg * s * x_[kU] + m.alpha_x_m_s2 + x_[kAccBiasX],
        -m.lambda1_y_N_per_unit_m_s / m.mass_kg * s * x_[kV] + m.alpha_y_m_s2 + x_[kAccBiasY],
        -x_[kThrustScale] * m.k_F_N_per_unit2 / m.mass_kg * omega_true_.squaredNorm();
  } else {
    const double g = m.gravity_m_s2;
    f_true << g * std::sin(x_[kTheta]) + m.alpha_x_m_s2 + x_[kAccBiasX],
        -g * std::cos(x_[kTheta]) * std::sin(x_[kPhi]) + m.alpha_y_m_s2 + x_[kAccBiasY],
        -g * std::cos(x_[kTheta]) * std::cos(x_[kPhi]);
  }
  for (int i = 0; i < 3; ++i) {
    imu_.f_body_m_s2[i] = f_true[i] + noise * std::sqrt(m.R_acc_var_m2_s4[i]) * normal_(rng_);
  }
}

void SensorSim::Integrate(double dt_s) {
  // RK4 of the filter's own f with the true rates (f subtracts the bias state, so the
  // true bias is added back) and the true rotor speeds.
  int n = std::max(1, static_cast<int>(std::ceil(dt_s / params_.truth_step_s - 1e-9)));
  const double h = dt_s / n;
  const Eigen::Vector3d w = rate_true_ + x_.segment<3>(kBx);
  for (int i = 0; i < n; ++i) {
    const StateVec k1 = model_.Derivative(x_, w, omega_true_);
    const StateVec k2 = model_.Derivative(x_ + 0.5 * h * k1, w, omega_true_);
    const StateVec k3 = model_.Derivative(x_ + 0.5 * h * k2, w, omega_true_);
    const StateVec k4 = model_.Derivative(x_ + h * k3, w, omega_true_);
    x_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

void SensorSim::Step() {
  const EstimatorParams& m = params_.model;
  const double dt = params_.imu_period_s;
  const double t_end = t_s_ + dt;

  // Truth over the interval, stopping at each image time inside it.
  for (double t_img = NextImageTime(); t_img < t_end; t_img = NextImageTime()) {
    Integrate(t_img - t_s_);
    t_s_ = t_img;
    DeliveredCamera cam;
    cam.truth = x_;
    cam.fix.t_img_s = t_img;
    const double noise = params_.noise ? 1.0 : 0.0;
    for (int i = 0; i < 3; ++i) {
      cam.fix.p_ned_m[i] = x_[kN + i] + noise * std::sqrt(m.R_cam_var[i]) * normal_(rng_);
    }
    cam.fix.psi_rad = WrapPi(x_[kPsi] + noise * std::sqrt(m.R_cam_var[3]) * normal_(rng_));
    const double delay = params_.camera_delay_mean_s + params_.camera_delay_std_s * normal_(rng_);
    cam.arrival_s = t_img + std::max(0.0, delay);
    in_flight_.push_back(cam);
    ++images_taken_;
  }
  Integrate(t_end - t_s_);
  t_s_ = t_end;

  // Process noise Q as a random walk over the interval (the report: biases only).
  if (params_.noise) {
    for (int i = 0; i < kStateDim; ++i) x_[i] += std::sqrt(m.Q_diag_psd[i] * dt) * normal_(rng_);
  }
  x_[kPsi] = WrapPi(x_[kPsi]);
  MakeImuSample();
}

std::vector<DeliveredCamera> SensorSim::TakeArrivedCameras() {
  std::vector<DeliveredCamera> out;
  for (auto it = in_flight_.begin(); it != in_flight_.end();) {
    if (it->arrival_s <= t_s_) {
      out.push_back(*it);
      it = in_flight_.erase(it);
    } else {
      ++it;
    }
  }
  std::sort(out.begin(), out.end(), [](const DeliveredCamera& a, const DeliveredCamera& b) {
    return a.arrival_s < b.arrival_s;
  });
  return out;
}

StateVec StateError(const StateVec& x_est, const StateVec& x_truth) {
  StateVec e = x_est - x_truth;
  e[kPsi] = WrapPi(e[kPsi]);
  return e;
}

}  // namespace hexsim::fsw::testsupport
