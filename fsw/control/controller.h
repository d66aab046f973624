// The position controller of report Section II-D: differential-flatness feedforward
// from the reference trajectory plus LQR feedback on the state error of the linear
// model eq. (29), mapped through the inverse of eq. (27)-(28) to the board's inputs
// nu = [T phi theta r]. A pure law: the constant parameters and gain live in the
// controller, the only changing state (the optional position-error integral) is passed
// in by the caller, and nothing here reads a clock.
#pragma once

#include <cstdint>

#include <Eigen/Dense>

#include "fsw/control/flatness.h"
#include "fsw/control/lqr.h"
#include "fsw/control/trajectory.h"
#include "bridge/schema/schema.h"

namespace hexsim::fsw {

/// Everything the controller is configured with.
struct ControllerParams {
  FlatnessParams vehicle;            ///< mass and gravity of eq. (25)
  LqrWeights lqr;                    ///< Q, R weights and the integrator switch
  CommandLimits limits;              ///< saturations of the u_c -> nu map
  double integral_limit_m_s = 1.0;   ///< anti-windup clamp on each position-error integral (> 0) [m s]
};

/// Throws hexsim::InputError naming the field when any parameter is invalid.
void Validate(const ControllerParams& params);

/// The schema of ControllerParams (bridge/schema/schema.h): keys and ranges. The
/// vehicle (mass, gravity) is not in it; it is copied in from the flight software's
/// `vehicle`.
template <class V>
void VisitParams(V& v, ControllerParams& x) {
  v.Section("lqr", [&] {
    LqrWeights& w = x.lqr;
    v.Nums("q_pos_per_m2", w.q_pos_per_m2, 0, 1e9);
    v.Nums("q_vel_per_m2_s2", w.q_vel_per_m2_s2, 0, 1e9);
    v.Num("q_psi_per_rad2", w.q_psi_per_rad2, 0, 1e9);
    v.Nums("q_int_per_m2_s2", w.q_int_per_m2_s2, 0, 1e9);
    v.Nums("r_acc_per_m2_s4", w.r_acc_per_m2_s4, 1e-9, 1e9);
    v.Num("r_psi_rate_per_rad2_s2", w.r_psi_rate_per_rad2_s2, 1e-9, 1e9);
    v.Bool("use_integrator", w.use_integrator);
  });
  v.Num("integral_limit_m_s", x.integral_limit_m_s, 0.001, 100);
  v.Section("limits", [&] {
    CommandLimits& l = x.limits;
    v.Num("accel_max_horizontal_m_s2", l.accel_max_horizontal_m_s2, 0.01, 50);
    v.Num("accel_max_up_m_s2", l.accel_max_up_m_s2, 0.01, 50);
    v.Num("accel_max_down_m_s2", l.accel_max_down_m_s2, 0.01, 50);
    v.Num("max_tilt_rad", l.max_tilt_rad, 0.01, 1.5);
    v.Num("thrust_min_N", l.thrust_min_N, 0, 1000);
    v.Num("thrust_max_N", l.thrust_max_N, 0.1, 1000);
    v.Num("yaw_rate_max_rad_s", l.yaw_rate_max_rad_s, 0.01, 10);
  });
}

/// The controller's changing state, owned by the caller; zero at the start of a flight.
struct ControllerState {
  Eigen::Vector3d integral_p_error_ned_m_s = Eigen::Vector3d::Zero();  ///< integral of p - p_ref
};

/// The estimate the law acts on, in NED and the report's Euler angles.
struct ControlInput {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();    ///< position estimate
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();  ///< velocity estimate, NED (R_b^i times the body u, v, w, eq. (14))
  double phi_rad = 0.0;    ///< roll estimate (used by the eq. (28) inverse)
  double theta_rad = 0.0;  ///< pitch estimate (used by the eq. (28) inverse)
  double psi_rad = 0.0;    ///< heading estimate (state of eq. (24), and the heading of the eq. (27) inverse)
  double q_rad_s = 0.0;    ///< body pitch rate, gyro minus bias (used by the eq. (28) inverse)
  double dt_s = 0.0;       ///< time since the previous call (>= 0), integrates the integrator
};

/// Everything one evaluation of the law produced, for the command and for control.csv.
struct ControlOutput {
  AttitudeCommand command;           ///< nu to send, after the limits
  TrajectorySample reference;        ///< the reference the law tracked
  Eigen::Matrix<double, 7, 1> error = Eigen::Matrix<double, 7, 1>::Zero();  ///< x - x_ref of eq. (24), psi wrapped
  Eigen::Vector4d u_feedforward = Eigen::Vector4d::Zero();  ///< [a_ref; psi'_ref]
  Eigen::Vector4d u_feedback = Eigen::Vector4d::Zero();     ///< -K (x - x_ref), integral part included
  Eigen::Vector4d u_c_applied = Eigen::Vector4d::Zero();    ///< u_c the command realises after the limits
  uint32_t saturation = 0;           ///< OR of SaturationBit for every active limit
  bool integrating = false;          ///< the integral was advanced by this call
};

/// Flatness feedforward + LQR feedback position controller.
class FlatnessLqrController {
 public:
  /// Validates `params` and computes the LQR gain by solving the CARE; throws
  /// hexsim::InputError naming the field on bad parameters.
  explicit FlatnessLqrController(const ControllerParams& params);

  /// Evaluates the law: u_c = [a_ref; psi'_ref] - K [x - x_ref; integral], mapped to nu
  /// within the limits. With the integrator on, the integral of p - p_ref advances by
  /// dt_s (explicit Euler) only when the translational command is not saturated (so it
  /// cannot wind up) and is then clamped to +-integral_limit_m_s per axis; without it
  /// `state` is left untouched. Preconditions: `state` not null and in.dt_s finite and
  /// >= 0 (both checked, aborts); finite inputs and |phi|, |theta| < pi/2 (not checked:
  /// on a tumbling vehicle the estimate passes 90 degrees before the attitude-failure
  /// failsafe stops the motors; the yaw-rate command is then meaningless, but within its
  /// limit).
  ControlOutput Compute(const ControlInput& in, const TrajectorySample& reference,
                        ControllerState* state) const;

  /// Returns the parameters the controller was built with.
  const ControllerParams& params() const { return params_; }
  /// Returns the LQR design (model, weights, P and the 4 x 7 or 4 x 10 gain K).
  const LqrDesign& design() const { return design_; }
  /// Returns the thrust that balances gravity, m g.
  double hover_thrust_N() const { return params_.vehicle.mass_kg * params_.vehicle.gravity_m_s2; }

 private:
  ControllerParams params_;
  LqrDesign design_;
};

}  // namespace hexsim::fsw
