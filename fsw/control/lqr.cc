#include "fsw/control/lqr.h"

#include <string>
#include <string_view>

#include "bridge/wire/check.h"

namespace hexsim::fsw {
namespace {

// Throws unless `value` is finite and > 0 (strict) or >= 0 (not strict).
void CheckWeight(double value, std::string_view field, bool strict) {
  if (strict) {
    RequireFinitePositive(value, field);
  } else {
    RequireFiniteNonNegative(value, field);
  }
}

// Checks each axis of a weight, naming it as field[i].
void CheckAxes(const Eigen::Vector3d& values, std::string_view field, bool strict) {
  RequireEach(values, field, [strict](double value, const std::string& name) {
    CheckWeight(value, name, strict);
  });
}

}  // namespace

void Validate(const LqrWeights& weights) {
  CheckAxes(weights.q_pos_per_m2, "LqrWeights.q_pos_per_m2", true);
  CheckAxes(weights.q_vel_per_m2_s2, "LqrWeights.q_vel_per_m2_s2", false);
  CheckWeight(weights.q_psi_per_rad2, "LqrWeights.q_psi_per_rad2", true);
  CheckAxes(weights.q_int_per_m2_s2, "LqrWeights.q_int_per_m2_s2", weights.use_integrator);
  CheckAxes(weights.r_acc_per_m2_s4, "LqrWeights.r_acc_per_m2_s4", true);
  CheckWeight(weights.r_psi_rate_per_rad2_s2, "LqrWeights.r_psi_rate_per_rad2_s2", true);
}

void Eq29Model(bool use_integrator, Eigen::MatrixXd* A, Eigen::MatrixXd* B) {
  HEXSIM_CHECK(A != nullptr && B != nullptr);
  const int n = use_integrator ? kLqrStatesWithIntegrator : kLqrStates;
  // eq. (29): positions integrate velocities; u_c drives accelerations and psi'.
  A->setZero(n, n);
  B->setZero(n, kLqrInputs);
  A->block<3, 3>(0, 3).setIdentity();
  B->block<3, 3>(3, 0).setIdentity();
  (*B)(6, 3) = 1.0;
  // Integrator states: x_i' = p (the error integral in the error coordinates).
  if (use_integrator) A->block<3, 3>(7, 0).setIdentity();
}

LqrDesign DesignLqr(const LqrWeights& weights) {
  Validate(weights);
  LqrDesign design;
  Eq29Model(weights.use_integrator, &design.A, &design.B);
  const Eigen::Index n = design.A.rows();

  // Diagonal Q over [p, v, psi (, integral)] and R over [a, psi'].
  Eigen::VectorXd q(n);
  q.segment<3>(0) = weights.q_pos_per_m2;
  q.segment<3>(3) = weights.q_vel_per_m2_s2;
  q(6) = weights.q_psi_per_rad2;
  if (weights.use_integrator) q.segment<3>(7) = weights.q_int_per_m2_s2;
  design.Q = q.asDiagonal();
  Eigen::Vector4d r;
  r << weights.r_acc_per_m2_s4, weights.r_psi_rate_per_rad2_s2;
  design.R = r.asDiagonal();

  design.care = SolveCare(design.A, design.B, design.Q, design.R);
  return design;
}

}  // namespace hexsim::fsw
