#include "fsw/control/care.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "bridge/wire/check.h"

namespace hexsim::fsw {
namespace {

using Complex = std::complex<double>;
using MatrixXc = Eigen::MatrixXcd;

std::string Dims(const Eigen::MatrixXd& M) {
  std::ostringstream s;
  s << M.rows() << " x " << M.cols();
  return s.str();
}

void RequireAllFinite(const Eigen::MatrixXd& M, const char* name) {
  HEXSIM_REQUIRE(M.allFinite(), std::string("SolveCare: ") + name + " has a non-finite entry");
}

// Swaps the adjacent diagonal entries k, k+1 of the upper-triangular T by a unitary
// rotation G (T <- G^H T G, U <- U G), keeping T upper triangular. The first column of
// G is the eigenvector of the 2 x 2 block for its second eigenvalue.
void SwapAdjacent(MatrixXc* T, MatrixXc* U, Eigen::Index k) {
  const Complex t11 = (*T)(k, k);
  const Complex t12 = (*T)(k, k + 1);
  const Complex t22 = (*T)(k + 1, k + 1);
  Eigen::Vector2cd x(t12, t22 - t11);
  const double norm = x.norm();
  if (norm == 0.0) return;  // equal eigenvalues and a zero coupling: nothing to swap
  x /= norm;
  Eigen::Matrix2cd G;
  G << x(0), -std::conj(x(1)), x(1), std::conj(x(0));
  T->middleRows(k, 2) = G.adjoint() * T->middleRows(k, 2);
  T->middleCols(k, 2) = T->middleCols(k, 2) * G;
  U->middleCols(k, 2) = U->middleCols(k, 2) * G;
  (*T)(k + 1, k) = 0.0;
  (*T)(k, k) = t22;
  (*T)(k + 1, k + 1) = t11;
}

// Residual matrix of the CARE for P.
Eigen::MatrixXd CareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& P) {
  return A.transpose() * P + P * A - P * S * P + Q;
}

}  // namespace

double SpectralAbscissa(const Eigen::MatrixXd& M) {
  HEXSIM_CHECK(M.rows() == M.cols());
  if (M.size() == 0) return -std::numeric_limits<double>::infinity();
  Eigen::EigenSolver<Eigen::MatrixXd> eig(M, /*computeEigenvectors=*/false);
  return eig.eigenvalues().real().maxCoeff();
}

double CareResidualRelative(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                            const Eigen::MatrixXd& P) {
  HEXSIM_CHECK(A.rows() == A.cols() && B.rows() == A.rows() && Q.rows() == A.rows() &&
               Q.cols() == A.cols() && R.rows() == B.cols() && R.cols() == B.cols() &&
               P.rows() == A.rows() && P.cols() == A.cols());
  const Eigen::MatrixXd S = B * R.ldlt().solve(B.transpose());
  const Eigen::MatrixXd AtP = A.transpose() * P;
  const Eigen::MatrixXd PA = P * A;
  const Eigen::MatrixXd PSP = P * S * P;
  const double scale = AtP.norm() + PA.norm() + PSP.norm() + Q.norm();
  const double residual = (AtP + PA - PSP + Q).norm();
  return scale > 0.0 ? residual / scale : residual;
}

Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& M) {
  if (A.rows() != A.cols() || M.rows() != A.rows() || M.cols() != A.cols()) {
    throw InputError("SolveLyapunov: A is " + Dims(A) + " and M is " + Dims(M) +
                                "; both must be the same square size");
  }
  const Eigen::Index n = A.rows();
  if (n == 0) return Eigen::MatrixXd(0, 0);

  // A = V S V^H with S upper triangular; then A^T = A^H = V S^H V^H and with
  // Y = V^H X V the equation becomes S^H Y + Y S = -V^H M V =: C.
  Eigen::ComplexSchur<MatrixXc> schur(A.cast<Complex>());
  const MatrixXc& S = schur.matrixT();
  const MatrixXc& V = schur.matrixU();
  const MatrixXc C = -(V.adjoint() * M.cast<Complex>() * V);
  const MatrixXc SH = S.adjoint();  // lower triangular
  const double scale = std::max(S.cwiseAbs().maxCoeff(), 1.0);

  // Column j of Y: (S^H + S_jj I) y_j = c_j - sum_{k<j} S_kj y_k, a lower-triangular solve.
  MatrixXc Y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXcd rhs = C.col(j);
    for (Eigen::Index k = 0; k < j; ++k) rhs -= S(k, j) * Y.col(k);
    MatrixXc L = SH;
    L.diagonal().array() += S(j, j);
    if (L.diagonal().cwiseAbs().minCoeff() <= 1e-14 * scale) {
      throw InputError(
          "SolveLyapunov: singular equation (two eigenvalues of A sum to zero)");
    }
    Y.col(j) = L.triangularView<Eigen::Lower>().solve(rhs);
  }
  Eigen::MatrixXd X = (V * Y * V.adjoint()).real();
  return 0.5 * (X + X.transpose());
}

CareSolution SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                       const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  // Check the arguments: dimensions, finiteness, symmetry, R positive definite.
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  if (A.cols() != n || n == 0) {
    throw InputError("SolveCare: A must be square and non-empty, got " + Dims(A));
  }
  if (B.rows() != n || m == 0) {
    throw InputError("SolveCare: B must have " + std::to_string(n) +
                                " rows and at least one column, got " + Dims(B));
  }
  if (Q.rows() != n || Q.cols() != n) {
    throw InputError("SolveCare: Q must be " + Dims(A) + ", got " + Dims(Q));
  }
  if (R.rows() != m || R.cols() != m) {
    throw InputError("SolveCare: R must be " + std::to_string(m) + " x " +
                                std::to_string(m) + ", got " + Dims(R));
  }
  RequireAllFinite(A, "A");
  RequireAllFinite(B, "B");
  RequireAllFinite(Q, "Q");
  RequireAllFinite(R, "R");
  const double q_scale = std::max(Q.cwiseAbs().maxCoeff(), 1.0);
  if ((Q - Q.transpose()).cwiseAbs().maxCoeff() > 1e-12 * q_scale) {
    throw InputError("SolveCare: Q is not symmetric");
  }
  const double r_scale = std::max(R.cwiseAbs().maxCoeff(), 1.0);
  if ((R - R.transpose()).cwiseAbs().maxCoeff() > 1e-12 * r_scale) {
    throw InputError("SolveCare: R is not symmetric");
  }
  const Eigen::LLT<Eigen::MatrixXd> r_llt(R);
  if (r_llt.info() != Eigen::Success) {
    throw InputError("SolveCare: R is not positive definite");
  }
  const Eigen::MatrixXd Rinv_Bt = r_llt.solve(B.transpose());
  const Eigen::MatrixXd S = B * Rinv_Bt;

  // Hamiltonian H = [[A, -S], [-Q, -A^T]] in complex Schur form H = U T U^H.
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -S, -Q, -A.transpose();
  Eigen::ComplexSchur<MatrixXc> schur(H.cast<Complex>());
  if (schur.info() != Eigen::Success) {
    throw InputError("SolveCare: Schur decomposition of the Hamiltonian failed");
  }
  MatrixXc T = schur.matrixT();
  MatrixXc U = schur.matrixU();

  // No stabilising solution when an eigenvalue lies on the imaginary axis.
  const double h_scale = std::max(H.cwiseAbs().maxCoeff(), 1.0);
  const double axis_tol = 1e-9 * h_scale;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (std::abs(T(i, i).real()) <= axis_tol) {
      throw InputError(
          "SolveCare: the Hamiltonian has an eigenvalue on the imaginary axis; (A, B) is "
          "not stabilisable or (Q, A) has an undetectable mode there");
    }
  }

  // Reorder: bubble the stable eigenvalues (Re < 0) to the leading n positions.
  for (Eigen::Index pass = 0; pass < 2 * n; ++pass) {
    bool swapped = false;
    for (Eigen::Index k = 0; k + 1 < 2 * n; ++k) {
      if (T(k, k).real() > 0.0 && T(k + 1, k + 1).real() < 0.0) {
        SwapAdjacent(&T, &U, k);
        swapped = true;
      }
    }
    if (!swapped) break;
  }
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const bool stable = T(i, i).real() < 0.0;
    if (stable != (i < n)) {
      throw InputError(
          "SolveCare: the Hamiltonian does not split into n stable and n unstable "
          "eigenvalues");
    }
  }

  // P = U21 U11^-1 from the stable invariant subspace.
  const MatrixXc U11 = U.topLeftCorner(n, n);
  const MatrixXc U21 = U.bottomLeftCorner(n, n);
  // U has orthonormal columns, so a tiny singular value of U11 means the stable
  // subspace is not the graph of any P: an uncontrollable unstable mode.
  const Eigen::JacobiSVD<MatrixXc> svd(U11);
  if (svd.singularValues().minCoeff() < 1e-12) {
    throw InputError(
        "SolveCare: no stabilising solution; (A, B) is not stabilisable (U11 singular)");
  }
  const MatrixXc Pc = Eigen::PartialPivLU<MatrixXc>(U11.transpose())
                          .solve(U21.transpose())
                          .transpose();
  Eigen::MatrixXd P = Pc.real();
  P = 0.5 * (P + P.transpose());

  // Newton-Kleinman refinement: K = R^-1 B^T P, solve (A - BK)^T X + X (A - BK) +
  // Q + K^T R K = 0; keep a step only while it lowers the residual.
  CareSolution out;
  double residual = CareResidual(A, S, Q, P).norm();
  for (int it = 0; it < 8 && residual > 0.0; ++it) {
    const Eigen::MatrixXd K = Rinv_Bt * P;
    const Eigen::MatrixXd Ac = A - B * K;
    Eigen::MatrixXd X;
    try {
      X = SolveLyapunov(Ac, Q + K.transpose() * R * K);
    } catch (const std::invalid_argument&) {
      break;
    }
    const double next = CareResidual(A, S, Q, X).norm();
    if (!(next < residual)) break;
    P = X;
    residual = next;
    ++out.newton_iterations;
  }

  out.P = P;
  out.K = Rinv_Bt * P;
  if (!(SpectralAbscissa(A - B * out.K) < 0.0)) {
    throw InputError("SolveCare: the solution found does not stabilise A - B K");
  }
  out.residual_relative = CareResidualRelative(A, B, Q, R, P);
  return out;
}

}  // namespace hexsim::fsw
