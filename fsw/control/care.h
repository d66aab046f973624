// Continuous algebraic Riccati equation (CARE) and Lyapunov solvers, used to compute
// the LQR gain of the position controller (report Section II-D) at start-up from the
// configured weights, with Eigen only.
//
// The CARE A^T P + P A - P B R^-1 B^T P + Q = 0 is solved by the Hamiltonian Schur
// method: the Hamiltonian [[A, -B R^-1 B^T], [-Q, -A^T]] is brought to complex Schur
// form, reordered so that its n stable eigenvalues come first, and P = U21 U11^-1 is
// read off the stable invariant subspace. Newton-Kleinman iterations (each a Lyapunov
// solve by the Bartels-Stewart method) then polish P to working precision.
#pragma once

#include <Eigen/Dense>

namespace hexsim::fsw {

/// The stabilising solution of a CARE and the optimal state-feedback gain.
struct CareSolution {
  Eigen::MatrixXd P;               ///< stabilising solution, symmetric n x n
  Eigen::MatrixXd K;               ///< optimal gain R^-1 B^T P, m x n (u = -K x)
  double residual_relative = 0.0;  ///< CareResidualRelative() of P
  int newton_iterations = 0;       ///< Newton-Kleinman refinement steps taken after the Schur step
};

/// Solves A^T P + P A - P B R^-1 B^T P + Q = 0 for its stabilising solution P (so that
/// A - B K is Hurwitz) and returns P with K = R^-1 B^T P. A is n x n, B is n x m, Q is
/// a symmetric positive semi-definite n x n matrix and R a symmetric positive definite
/// m x m matrix. Throws hexsim::InputError naming the argument when a dimension is
/// wrong, an entry is not finite, Q is not symmetric or R is not symmetric positive
/// definite, and when no stabilising solution exists (the Hamiltonian has eigenvalues
/// on the imaginary axis: (A, B) not stabilisable or (Q, A) with an undetectable mode
/// there).
CareSolution SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                       const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Returns ||A^T P + P A - P B R^-1 B^T P + Q||_F divided by the sum of the Frobenius
/// norms of its four terms (0 for an exact solution); dimensions must match as for
/// SolveCare (checked, aborts) and R must be invertible.
double CareResidualRelative(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                            const Eigen::MatrixXd& P);

/// Solves the Lyapunov equation A^T X + X A + M = 0 for X by the Bartels-Stewart method
/// on the complex Schur form of A; A and M are n x n, M symmetric, and the solution is
/// unique when no two eigenvalues of A sum to zero (true whenever A is Hurwitz).
/// Throws hexsim::InputError when the dimensions differ or the equation is
/// singular (two eigenvalues of A sum to zero within round-off).
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& M);

/// Returns the largest real part of the eigenvalues of the square matrix M (checked,
/// aborts); M is
/// Hurwitz (asymptotically stable as x' = M x) exactly when the value is negative.
double SpectralAbscissa(const Eigen::MatrixXd& M);

}  // namespace hexsim::fsw
