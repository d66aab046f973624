#include "bridge/flightctrl/inner_loop.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::flightctrl {
namespace {

double Clamp(double v, double limit) { return std::clamp(v, -limit, limit); }

// Tilt from the specific force at rest, f = -R_ned_body^T g (body FRD).
void AccTilt(const Eigen::Vector3d& f, double* roll_rad, double* nick_rad) {
  *roll_rad = std::atan2(-f.y(), -f.z());
  *nick_rad = std::atan2(f.x(), std::hypot(f.y(), f.z()));
}

}  // namespace

// Eq. (16), rows motor 1..6, columns (base, delta_phi, delta_theta, delta_psi).
sim::RotorArray MixHexa(double base, double d_phi, double d_theta, double d_psi) {
  return {base + d_theta - d_psi,          // 1 front
          base - d_phi + d_theta + d_psi,  // 2 front right
          base - d_phi - d_theta - d_psi,  // 3 back right
          base - d_theta + d_psi,          // 4 back
          base + d_phi - d_theta - d_psi,  // 5 back left
          base + d_phi + d_theta + d_psi}; // 6 front left
}

AttitudeFilter::AttitudeFilter(const FlightCtrlParams& params)
    : tau_s_(params.acc_correction_tau_s),
      window_(params.acc_correction_window),
      gravity_m_s2_(params.gravity_m_s2) {}

void AttitudeFilter::Update(const ImuReading& imu, double dt_s) {
  HEXSIM_CHECK(dt_s > 0.0);
  const Eigen::Vector3d& f = imu.f_frd_m_s2;
  const double f_rel = f.norm() / gravity_m_s2_;
  const bool acc_usable = std::abs(f_rel - 1.0) <= window_;

  // Gyro integration, eq. (13).
  const double p = imu.w_frd_rad_s.x(), q = imu.w_frd_rad_s.y(), r = imu.w_frd_rad_s.z();
  const double sphi = std::sin(roll_rad_), cphi = std::cos(roll_rad_);
  const double cth = std::cos(nick_rad_), tth = std::tan(nick_rad_);
  roll_rad_ += (p + sphi * tth * q + cphi * tth * r) * dt_s;
  nick_rad_ += (cphi * q - sphi * r) * dt_s;
  heading_rad_ += (sphi * q + cphi * r) / cth * dt_s;
  heading_rad_ = std::fmod(heading_rad_, 2.0 * kPi);
  if (heading_rad_ < 0.0) heading_rad_ += 2.0 * kPi;

  // Slow accelerometer correction (drift compensation) while |f| is near g.
  if (tau_s_ > 0.0 && acc_usable) {
    double roll_acc, nick_acc;
    AccTilt(f, &roll_acc, &nick_acc);
    const double k = std::min(1.0, dt_s / tau_s_);
    roll_rad_ += k * (roll_acc - roll_rad_);
    nick_rad_ += k * (nick_acc - nick_rad_);
  }
}

InnerLoop::InnerLoop(const FlightCtrlParams& params) : params_(params), attitude_(params) {
  ValidateFlightCtrlParams(params_);
}

const sim::RotorArray& InnerLoop::Step(const ImuReading& imu, const StickSetpoint& sp, bool motors_on,
                                       double dt_s) {
  HEXSIM_CHECK(dt_s > 0.0);
  const FlightCtrlParams& P = params_;
  attitude_.Update(imu, dt_s);

  // Motors off: no output, integrators cleared.
  if (!motors_on) {
    roll_integral_unit_ = nick_integral_unit_ = yaw_integral_unit_ = 0.0;
    gas_in_use_unit_ = delta_phi_unit_ = delta_theta_unit_ = delta_psi_unit_ = 0.0;
    motor_unit_.fill(0.0);
    return motor_unit_;
  }

  // Setpoints from the stick sums.
  const double roll_sp_rad = sp.roll_stick * P.angle_rad_per_stick_unit;
  const double nick_sp_rad = sp.nick_stick * P.angle_rad_per_stick_unit;
  const double r_sp_rad_s = sp.yaw_stick * P.yaw_rate_rad_s_per_stick_unit;
  gas_in_use_unit_ = std::clamp(sp.gas_unit, P.gas_min_unit, P.gas_max_unit);
  const bool integrate = gas_in_use_unit_ >= P.integrator_min_gas_unit;

  // Nick/roll: P on the angle error (Gyro_I), D on the gyro rate (Gyro_P), I on the error.
  const double e_roll = roll_sp_rad - attitude_.roll_rad();
  const double e_nick = nick_sp_rad - attitude_.nick_rad();
  if (integrate) {
    roll_integral_unit_ = Clamp(roll_integral_unit_ + P.angle_integral_gain_unit_per_rad_s * e_roll * dt_s,
                                P.angle_integral_limit_unit);
    nick_integral_unit_ = Clamp(nick_integral_unit_ + P.angle_integral_gain_unit_per_rad_s * e_nick * dt_s,
                                P.angle_integral_limit_unit);
  } else {
    roll_integral_unit_ = nick_integral_unit_ = 0.0;
  }
  // The axis control's share of the thrust: at most Dynamic_Stability / 64 of the gas.
  const double attitude_limit_unit =
      std::min(P.attitude_limit_unit, P.dynamic_stability / 64.0 * gas_in_use_unit_);
  delta_phi_unit_ = Clamp(P.angle_gain_unit_per_rad * e_roll - P.rate_gain_unit_per_rad_s * imu.w_frd_rad_s.x() +
                              roll_integral_unit_,
                          attitude_limit_unit);
  delta_theta_unit_ = Clamp(P.angle_gain_unit_per_rad * e_nick - P.rate_gain_unit_per_rad_s * imu.w_frd_rad_s.y() +
                                nick_integral_unit_,
                            attitude_limit_unit);

  // Yaw: PI on the yaw-rate error (Gyro_Gier_P, Gyro_Gier_I).
  const double e_r = r_sp_rad_s - imu.w_frd_rad_s.z();
  if (integrate) {
    yaw_integral_unit_ =
        Clamp(yaw_integral_unit_ + P.yaw_rate_integral_gain_unit_per_rad * e_r * dt_s, P.yaw_limit_unit);
  } else {
    yaw_integral_unit_ = 0.0;
  }
  delta_psi_unit_ = Clamp(P.yaw_rate_gain_unit_per_rad_s * e_r + yaw_integral_unit_, P.yaw_limit_unit);

  // Mixer, eq. (16), then the Gas_Min/Gas_Max clamp in steps of the motor resolution.
  const sim::RotorArray mixed = MixHexa(gas_in_use_unit_, delta_phi_unit_, delta_theta_unit_, delta_psi_unit_);
  const double step = P.motor_resolution_unit;
  for (int i = 0; i < sim::kNumRotors; ++i) {
    motor_unit_[i] = step * std::nearbyint(std::clamp(mixed[i], P.gas_min_unit, P.gas_max_unit) / step);
  }
  return motor_unit_;
}

}  // namespace hexsim::flightctrl
