// Differential-flatness maps between the controller's input u_c = [n'' e'' d'' psi']
// (kinematic acceleration in NED and heading rate, eq. (26)) and the inputs the
// FlightCtrl board expects, nu = [T phi theta r] (report Section II-D).
//
// Forward: eq. (25) gives the NED acceleration from thrust and attitude, eq. (28) the
// heading rate from the body rates. Inverse ("f^-1" of the report's Fig. 6): the thrust
// vector z = T R_b^i e3 = m (g e3 - a) gives T = |z|; rotating z by -psi gives
// [cos(phi) sin(theta), -sin(phi), cos(phi) cos(theta)] T, hence phi and theta; eq. (28)
// solved for r gives r = (psi' cos(theta) - q sin(phi)) / cos(phi). Angles are the
// report's ZYX Euler angles of the body FRD frame with respect to NED.
#pragma once

#include <cstdint>

#include <Eigen/Dense>

namespace hexsim::fsw {

/// The command nu of Section II-D in SI units; the app converts it to ExternControl units.
struct AttitudeCommand {
  double thrust_N = 0.0;   ///< total rotor thrust T along -k_b
  double phi_rad = 0.0;    ///< roll angle setpoint
  double theta_rad = 0.0;  ///< pitch angle setpoint
  double r_rad_s = 0.0;    ///< body yaw-rate setpoint (FRD)
};

/// Constants of the translational model eq. (25).
struct FlatnessParams {
  double mass_kg = 2.0;         ///< m_h, vehicle mass (> 0)
  double gravity_m_s2 = 9.81;   ///< g (> 0)
};

/// Throws hexsim::InputError naming the field when a value is not finite or not > 0.
void Validate(const FlatnessParams& params);

/// Saturation limits applied when u_c is mapped to nu; every one is configurable.
/// Requires 0 < max_tilt_rad < pi/2, 0 <= thrust_min_N < m g < thrust_max_N and every
/// other limit finite and > 0.
struct CommandLimits {
  double accel_max_horizontal_m_s2 = 3.0;  ///< bound on |[n'' e'']| of u_c
  double accel_max_up_m_s2 = 4.0;          ///< bound on the upward acceleration, -d''
  double accel_max_down_m_s2 = 4.0;        ///< bound on the downward acceleration, d''
  double max_tilt_rad = 0.35;              ///< bound on the angle between k_b and the vertical (bounds |phi| and |theta|)
  double thrust_min_N = 2.0;               ///< lower bound on the vertical thrust component T cos(phi) cos(theta)
  double thrust_max_N = 40.0;              ///< upper bound on T
  double yaw_rate_max_rad_s = 1.0;         ///< bound on |r|
};

/// Throws hexsim::InputError naming the field when a limit is not finite or
/// violates the ranges stated on CommandLimits (which need `vehicle` for m g).
void Validate(const CommandLimits& limits, const FlatnessParams& vehicle);

/// Bits of LimitedCommand::saturation; each says which limit was active.
enum SaturationBit : uint32_t {
  kSatAccelHorizontal = 1u << 0,  ///< |[n'' e'']| clipped to accel_max_horizontal_m_s2
  kSatAccelUp = 1u << 1,          ///< -d'' clipped to accel_max_up_m_s2
  kSatAccelDown = 1u << 2,        ///< d'' clipped to accel_max_down_m_s2
  kSatThrustMin = 1u << 3,        ///< vertical thrust raised to thrust_min_N
  kSatThrustMax = 1u << 4,        ///< thrust (vertical, then horizontal share) clipped to thrust_max_N
  kSatTilt = 1u << 5,             ///< horizontal thrust clipped to the max_tilt_rad cone
  kSatYawRate = 1u << 6,          ///< r clipped to yaw_rate_max_rad_s
};

/// Mask of the bits that limit the translational part (n, e, d) of u_c.
inline constexpr uint32_t kSatTranslationalMask = kSatAccelHorizontal | kSatAccelUp |
                                                  kSatAccelDown | kSatThrustMin |
                                                  kSatThrustMax | kSatTilt;

/// Returns R_b^i(psi, theta, phi), the rotation from body FRD to NED (the matrix of
/// eq. (14)); v_ned = R v_body.
Eigen::Matrix3d RotationBodyToNed(double phi_rad, double theta_rad, double psi_rad);

/// Returns the NED acceleration of eq. (25), R_b^i [0 0 -T]^T / m + [0 0 g]^T, for
/// thrust `thrust_N` at attitude (phi, theta, psi); params must be valid.
Eigen::Vector3d AccelerationFromThrust(double thrust_N, double phi_rad, double theta_rad,
                                       double psi_rad, const FlatnessParams& params);

/// Returns the heading rate psi' of eq. (28), q sin(phi)/cos(theta) + r cos(phi)/cos(theta),
/// meaningful for |theta| < pi/2. Not checked: the attitude is the estimate, which may pass
/// 90 degrees on a tumbling vehicle; the formula's value is returned there as well.
double HeadingRateFromBodyRates(double phi_rad, double theta_rad, double q_rad_s,
                                double r_rad_s);

/// Thrust and tilt that realise a translational acceleration (inverse of eq. (25)).
struct ThrustAttitude {
  double thrust_N = 0.0;   ///< T >= 0
  double phi_rad = 0.0;    ///< in [-pi/2, pi/2]
  double theta_rad = 0.0;  ///< in (-pi, pi]
};

/// Inverts eq. (25) exactly without limits: returns T, phi, theta such that
/// AccelerationFromThrust(T, phi, theta, psi) == a_ned_m_s2 up to round-off. For
/// a_ned_m_s2 == g e3 (free fall, T = 0) the attitude is undefined and 0, 0 is returned.
ThrustAttitude InvertTranslational(const Eigen::Vector3d& a_ned_m_s2, double psi_rad,
                                   const FlatnessParams& params);

/// Inverts eq. (28) for the body yaw rate: r = (psi' cos(theta) - q sin(phi)) / cos(phi),
/// meaningful for |phi| < pi/2 and |theta| < pi/2. Not checked, as for
/// HeadingRateFromBodyRates; the caller bounds the result by the yaw-rate limit.
double YawRateFromHeadingRate(double psi_rate_rad_s, double phi_rad, double theta_rad,
                              double q_rad_s);

/// The command that realises u_c within the limits, with what was actually applied.
struct LimitedCommand {
  AttitudeCommand command;     ///< nu sent to the board (after the limits)
  Eigen::Vector4d u_c_applied; ///< [n'' e'' d'' psi'] that `command` realises by eq. (25), (28)
  uint32_t saturation = 0;     ///< OR of SaturationBit for every active limit
};

/// Maps u_c = [n'' e'' d'' psi'] to nu within `limits`: clips the acceleration bounds,
/// then the vertical thrust to [thrust_min_N, thrust_max_N], then the horizontal thrust
/// to the tilt cone and to thrust_max_N, inverts eq. (25) at heading `psi_rad`, and
/// inverts eq. (28) at the current (phi_now, theta_now, q_now) for r, clipped to
/// yaw_rate_max_rad_s. Without an active limit the result equals the exact inverse.
/// Preconditions: params and limits valid, |phi_now| and |theta_now| < pi/2.
LimitedCommand MapToAttitudeCommand(const Eigen::Vector4d& u_c, double psi_rad,
                                    double phi_now_rad, double theta_now_rad,
                                    double q_now_rad_s, const FlatnessParams& params,
                                    const CommandLimits& limits);

}  // namespace hexsim::fsw
