#include "fsw/control/controller.h"

#include <cmath>

#include "bridge/wire/check.h"

namespace hexsim::fsw {

void Validate(const ControllerParams& params) {
  Validate(params.vehicle);
  Validate(params.lqr);
  Validate(params.limits, params.vehicle);
  RequireFinitePositive(params.integral_limit_m_s, "ControllerParams.integral_limit_m_s");
}

namespace {
const ControllerParams& Checked(const ControllerParams& params) {
  Validate(params);
  return params;
}
}  // namespace

FlatnessLqrController::FlatnessLqrController(const ControllerParams& params)
    : params_(Checked(params)), design_(DesignLqr(params.lqr)) {}

ControlOutput FlatnessLqrController::Compute(const ControlInput& in,
                                             const TrajectorySample& reference,
                                             ControllerState* state) const {
  HEXSIM_CHECK(state != nullptr);
  HEXSIM_CHECK(std::isfinite(in.dt_s) && in.dt_s >= 0.0);
  ControlOutput out;
  out.reference = reference;

  // State error of eq. (24), heading wrapped.
  out.error.segment<3>(0) = in.p_ned_m - reference.p_ned_m;
  out.error.segment<3>(3) = in.v_ned_m_s - reference.v_ned_m_s;
  out.error(6) = WrapHeading(in.psi_rad - reference.psi_rad);

  // Flatness feedforward plus LQR feedback, u_c = u_ff - K [e; integral].
  out.u_feedforward.head<3>() = reference.a_ned_m_s2;
  out.u_feedforward(3) = reference.psi_rate_rad_s;
  const Eigen::MatrixXd& K = design_.care.K;
  out.u_feedback = -K.leftCols<kLqrStates>() * out.error;
  if (params_.lqr.use_integrator) {
    out.u_feedback -= K.rightCols<3>() * state->integral_p_error_ned_m_s;
  }
  const Eigen::Vector4d u_c = out.u_feedforward + out.u_feedback;

  // Inverse of eq. (27)-(28) within the limits, at the estimated heading and attitude.
  const LimitedCommand limited =
      MapToAttitudeCommand(u_c, in.psi_rad, in.phi_rad, in.theta_rad, in.q_rad_s,
                           params_.vehicle, params_.limits);
  out.command = limited.command;
  out.u_c_applied = limited.u_c_applied;
  out.saturation = limited.saturation;

  // Integrator with anti-windup: advance only while the translational command is not
  // saturated, then clamp each axis.
  if (params_.lqr.use_integrator && (out.saturation & kSatTranslationalMask) == 0) {
    Eigen::Vector3d& integral = state->integral_p_error_ned_m_s;
    integral += out.error.head<3>() * in.dt_s;
    const double limit = params_.integral_limit_m_s;
    integral = integral.cwiseMax(-limit).cwiseMin(limit);
    out.integrating = true;
  }
  return out;
}

}  // namespace hexsim::fsw
