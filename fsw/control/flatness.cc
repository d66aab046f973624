#include "fsw/control/flatness.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::fsw {

void Validate(const FlatnessParams& params) {
  RequireFinitePositive(params.mass_kg, "FlatnessParams.mass_kg");
  RequireFinitePositive(params.gravity_m_s2, "FlatnessParams.gravity_m_s2");
}

void Validate(const CommandLimits& limits, const FlatnessParams& vehicle) {
  Validate(vehicle);
  RequireFinitePositive(limits.accel_max_horizontal_m_s2, "CommandLimits.accel_max_horizontal_m_s2");
  RequireFinitePositive(limits.accel_max_up_m_s2, "CommandLimits.accel_max_up_m_s2");
  RequireFinitePositive(limits.accel_max_down_m_s2, "CommandLimits.accel_max_down_m_s2");
  RequireFinitePositive(limits.yaw_rate_max_rad_s, "CommandLimits.yaw_rate_max_rad_s");
  if (!std::isfinite(limits.max_tilt_rad) || limits.max_tilt_rad <= 0.0 ||
      limits.max_tilt_rad >= kPi / 2) {
    ThrowFieldError("CommandLimits.max_tilt_rad", "in (0, pi/2)", limits.max_tilt_rad);
  }
  const double weight_N = vehicle.mass_kg * vehicle.gravity_m_s2;
  if (!std::isfinite(limits.thrust_min_N) || limits.thrust_min_N < 0.0 ||
      limits.thrust_min_N >= weight_N) {
    ThrowFieldError("CommandLimits.thrust_min_N", "finite, >= 0 and below the weight m g",
                    limits.thrust_min_N);
  }
  if (!std::isfinite(limits.thrust_max_N) || limits.thrust_max_N <= weight_N) {
    ThrowFieldError("CommandLimits.thrust_max_N", "finite and above the weight m g",
                    limits.thrust_max_N);
  }
}

Eigen::Matrix3d RotationBodyToNed(double phi_rad, double theta_rad, double psi_rad) {
  // eq. (14): R_b^i = Rz(psi) Ry(theta) Rx(phi).
  const double cf = std::cos(phi_rad), sf = std::sin(phi_rad);
  const double ct = std::cos(theta_rad), st = std::sin(theta_rad);
  const double cp = std::cos(psi_rad), sp = std::sin(psi_rad);
  Eigen::Matrix3d R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,
       ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
       -st, sf * ct, cf * ct;
  return R;
}

Eigen::Vector3d AccelerationFromThrust(double thrust_N, double phi_rad, double theta_rad,
                                       double psi_rad, const FlatnessParams& params) {
  // eq. (25): a = R_b^i [0 0 -T]^T / m + [0 0 g]^T.
  const Eigen::Matrix3d R = RotationBodyToNed(phi_rad, theta_rad, psi_rad);
  return -thrust_N / params.mass_kg * R.col(2) + Eigen::Vector3d(0.0, 0.0, params.gravity_m_s2);
}

double HeadingRateFromBodyRates(double phi_rad, double theta_rad, double q_rad_s,
                                double r_rad_s) {
  // eq. (28)
  return (q_rad_s * std::sin(phi_rad) + r_rad_s * std::cos(phi_rad)) / std::cos(theta_rad);
}

ThrustAttitude InvertTranslational(const Eigen::Vector3d& a_ned_m_s2, double psi_rad,
                                   const FlatnessParams& params) {
  // Thrust vector z = T R_b^i e3 = m (g e3 - a), from eq. (25).
  const Eigen::Vector3d z =
      params.mass_kg * (Eigen::Vector3d(0.0, 0.0, params.gravity_m_s2) - a_ned_m_s2);
  ThrustAttitude out;
  out.thrust_N = z.norm();
  if (out.thrust_N == 0.0) return out;
  // Rotate by -psi: w = Rz(-psi) z / T = [cos(phi) sin(theta), -sin(phi), cos(phi) cos(theta)].
  const double cp = std::cos(psi_rad), sp = std::sin(psi_rad);
  const double wx = (cp * z.x() + sp * z.y()) / out.thrust_N;
  const double wy = (-sp * z.x() + cp * z.y()) / out.thrust_N;
  const double wz = z.z() / out.thrust_N;
  out.phi_rad = std::asin(std::clamp(-wy, -1.0, 1.0));
  out.theta_rad = std::atan2(wx, wz);
  return out;
}

double YawRateFromHeadingRate(double psi_rate_rad_s, double phi_rad, double theta_rad,
                              double q_rad_s) {
  // eq. (28) solved for r.
  return (psi_rate_rad_s * std::cos(theta_rad) - q_rad_s * std::sin(phi_rad)) /
         std::cos(phi_rad);
}

LimitedCommand MapToAttitudeCommand(const Eigen::Vector4d& u_c, double psi_rad,
                                    double phi_now_rad, double theta_now_rad,
                                    double q_now_rad_s, const FlatnessParams& params,
                                    const CommandLimits& limits) {
  LimitedCommand out;
  const double m = params.mass_kg;
  const double g = params.gravity_m_s2;

  // Acceleration bounds on u_c: horizontal magnitude, then up / down.
  Eigen::Vector3d a = u_c.head<3>();
  const double a_h = a.head<2>().norm();
  if (a_h > limits.accel_max_horizontal_m_s2) {
    a.head<2>() *= limits.accel_max_horizontal_m_s2 / a_h;
    out.saturation |= kSatAccelHorizontal;
  }
  if (-a.z() > limits.accel_max_up_m_s2) {
    a.z() = -limits.accel_max_up_m_s2;
    out.saturation |= kSatAccelUp;
  } else if (a.z() > limits.accel_max_down_m_s2) {
    a.z() = limits.accel_max_down_m_s2;
    out.saturation |= kSatAccelDown;
  }

  // Thrust vector z = m (g e3 - a); vertical component first, within the thrust bounds.
  Eigen::Vector3d z = m * (Eigen::Vector3d(0.0, 0.0, g) - a);
  if (z.z() < limits.thrust_min_N) {
    z.z() = limits.thrust_min_N;
    out.saturation |= kSatThrustMin;
  } else if (z.z() > limits.thrust_max_N) {
    z.z() = limits.thrust_max_N;
    out.saturation |= kSatThrustMax;
  }
  // Horizontal component: inside the tilt cone and within the remaining thrust.
  const double z_h = z.head<2>().norm();
  const double tilt_bound = z.z() * std::tan(limits.max_tilt_rad);
  const double thrust_bound =
      std::sqrt(std::max(0.0, limits.thrust_max_N * limits.thrust_max_N - z.z() * z.z()));
  double z_h_max = tilt_bound;
  uint32_t horizontal_bit = kSatTilt;
  if (thrust_bound < tilt_bound) {
    z_h_max = thrust_bound;
    horizontal_bit = kSatThrustMax;
  }
  if (z_h > z_h_max) {
    z.head<2>() *= z_h_max / z_h;
    out.saturation |= horizontal_bit;
  }
  const Eigen::Vector3d a_applied = Eigen::Vector3d(0.0, 0.0, g) - z / m;

  // Inverse of eq. (27) at the heading psi.
  const ThrustAttitude ta = InvertTranslational(a_applied, psi_rad, params);
  out.command.thrust_N = ta.thrust_N;
  out.command.phi_rad = ta.phi_rad;
  out.command.theta_rad = ta.theta_rad;

  // Inverse of eq. (28) at the current attitude and pitch rate, then the yaw-rate bound.
  double r = YawRateFromHeadingRate(u_c(3), phi_now_rad, theta_now_rad, q_now_rad_s);
  if (std::abs(r) > limits.yaw_rate_max_rad_s) {
    r = std::copysign(limits.yaw_rate_max_rad_s, r);
    out.saturation |= kSatYawRate;
  }
  out.command.r_rad_s = r;

  out.u_c_applied.head<3>() = a_applied;
  out.u_c_applied(3) = (out.saturation & kSatYawRate)
                           ? HeadingRateFromBodyRates(phi_now_rad, theta_now_rad, q_now_rad_s, r)
                           : u_c(3);
  return out;
}

}  // namespace hexsim::fsw
