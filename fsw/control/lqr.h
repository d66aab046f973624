// LQR design for the linear position/heading model of report eq. (29).
//
// State x = [n e d n' e' d' psi] (eq. (24)), input u_c = [n'' e'' d'' psi'] (eq. (26)):
// A has the identity from velocities to positions, B the identity from u_c to
// accelerations and to the heading rate. Here u_c holds the kinematic acceleration, so
// the gravity term b g of eq. (29) is absorbed in u_c and removed again when u_c is
// inverted (flatness.h). With the integrator selected, three states holding the time
// integral of the position error [m s] are appended (x_i' = p), giving a 10-state model.
#pragma once

#include <Eigen/Dense>

#include "fsw/control/care.h"

namespace hexsim::fsw {

/// Number of states of the model of eq. (29) (eq. (24)).
inline constexpr int kLqrStates = 7;
/// Number of inputs of the model of eq. (29) (eq. (26)).
inline constexpr int kLqrInputs = 4;
/// Number of states with the position-error integrator appended.
inline constexpr int kLqrStatesWithIntegrator = 10;

/// Diagonal LQR weights, x^T Q x + u^T R u, each entry per axis (n, e, d); every weight
/// must be finite, the R weights strictly positive and the Q weights non-negative with
/// the position and heading weights strictly positive.
struct LqrWeights {
  Eigen::Vector3d q_pos_per_m2 = Eigen::Vector3d(4.0, 4.0, 6.0);         ///< Q on n, e, d [1/m^2]
  Eigen::Vector3d q_vel_per_m2_s2 = Eigen::Vector3d(1.0, 1.0, 1.5);      ///< Q on n', e', d' [s^2/m^2]
  double q_psi_per_rad2 = 2.0;                                          ///< Q on psi [1/rad^2]
  Eigen::Vector3d q_int_per_m2_s2 = Eigen::Vector3d(0.5, 0.5, 1.0);      ///< Q on the position-error integrals [1/(m s)^2]; used with the integrator only
  Eigen::Vector3d r_acc_per_m2_s4 = Eigen::Vector3d(1.0, 1.0, 1.0);      ///< R on n'', e'', d'' [s^4/m^2]
  double r_psi_rate_per_rad2_s2 = 1.0;                                  ///< R on psi' [s^2/rad^2]
  bool use_integrator = false;  ///< append the three position-error integral states
};

/// Throws hexsim::InputError naming the field (e.g. "LqrWeights.q_pos_per_m2[2]")
/// when a weight is not finite or outside the range stated on LqrWeights.
void Validate(const LqrWeights& weights);

/// The model, weights and gain of one LQR design.
struct LqrDesign {
  Eigen::MatrixXd A;  ///< 7 x 7 or 10 x 10 state matrix, eq. (29) (augmented with the integrator)
  Eigen::MatrixXd B;  ///< 7 x 4 or 10 x 4 input matrix, eq. (29)
  Eigen::MatrixXd Q;  ///< diagonal state weight
  Eigen::MatrixXd R;  ///< diagonal input weight
  CareSolution care;  ///< P and the gain K (4 x 7 or 4 x 10): u_c = u_ff - K (x - x_ref)
};

/// Returns the state matrix A and input matrix B of eq. (29), 7 states, or 10 states
/// with the position-error integrator appended when `use_integrator` is true.
/// Precondition (checked, aborts): A and B are not null.
void Eq29Model(bool use_integrator, Eigen::MatrixXd* A, Eigen::MatrixXd* B);

/// Validates the weights, builds the model and solves the CARE for the LQR gain;
/// throws hexsim::InputError naming the field on bad weights (as Validate).
LqrDesign DesignLqr(const LqrWeights& weights);

}  // namespace hexsim::fsw
