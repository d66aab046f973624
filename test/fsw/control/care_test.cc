// Tests of fsw/control/care.cc: the CARE solver against closed forms, random seeded
// systems and the report's eq. (29) model; the Lyapunov solver; bad input.
#include "fsw/control/care.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fsw/control/lqr.h"

namespace hexsim::fsw {
namespace {

Eigen::MatrixXd RandomMatrix(std::mt19937_64* rng, int rows, int cols, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = normal(*rng);
  return M;
}

TEST(CareTest, ScalarMatchesClosedForm) {
  // GIVEN x' = a x + b u with an unstable a; WHEN solved; THEN
  // P = r (a + sqrt(a^2 + q b^2 / r)) / b^2, the positive root of 2 a P - P^2 b^2 / r + q = 0.
  const double a = 0.7, b = 2.0, q = 3.0, r = 0.5;
  const CareSolution s = SolveCare(Eigen::MatrixXd::Constant(1, 1, a),
                                   Eigen::MatrixXd::Constant(1, 1, b),
                                   Eigen::MatrixXd::Constant(1, 1, q),
                                   Eigen::MatrixXd::Constant(1, 1, r));
  const double expected = r * (a + std::sqrt(a * a + q * b * b / r)) / (b * b);
  EXPECT_NEAR(s.P(0, 0), expected, 1e-12);
  EXPECT_NEAR(s.K(0, 0), b * expected / r, 1e-12);
  EXPECT_LT(a - b * s.K(0, 0), 0.0);
}

TEST(CareTest, DoubleIntegratorGainMatchesClosedForm) {
  // For x'' = u with Q = diag(qp, qv), R = r: K = [sqrt(qp/r), sqrt(qv/r + 2 sqrt(qp/r))].
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double qp = 4.0, qv = 1.0, r = 0.25;
  const CareSolution s =
      SolveCare(A, B, Eigen::Vector2d(qp, qv).asDiagonal().toDenseMatrix(),
                Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(s.K(0, 0), std::sqrt(qp / r), 1e-10);
  EXPECT_NEAR(s.K(0, 1), std::sqrt(qv / r + 2.0 * std::sqrt(qp / r)), 1e-10);
  EXPECT_LT(s.residual_relative, 1e-12);
}

TEST(CareTest, Eq29ModelSatisfiesRiccatiAndIsStable) {
  // The report's 7-state model and its 10-state integrator version, default weights.
  for (bool integrator : {false, true}) {
    LqrWeights w;
    w.use_integrator = integrator;
    const LqrDesign d = DesignLqr(w);
    const CareSolution& s = d.care;
    EXPECT_LT(CareResidualRelative(d.A, d.B, d.Q, d.R, s.P), 1e-9) << integrator;
    EXPECT_LT(s.residual_relative, 1e-9);
    EXPECT_LT(SpectralAbscissa(d.A - d.B * s.K), -1e-3) << integrator;
    EXPECT_LT((s.P - s.P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    // P is positive definite for Q > 0.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.P).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(CareTest, RandomSystemsSatisfyRiccatiAndAreStable) {
  // GIVEN 60 seeded random systems (often open-loop unstable), Q = C^T C + eps I, R SPD;
  // THEN the relative residual is below 1e-9 and A - B K is Hurwitz.
  std::mt19937_64 rng(20110601);
  std::uniform_int_distribution<int> n_dist(1, 9), m_dist(1, 4);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = n_dist(rng), m = m_dist(rng);
    const Eigen::MatrixXd A = RandomMatrix(&rng, n, n, 1.0);
    const Eigen::MatrixXd B = RandomMatrix(&rng, n, m, 1.0);
    const Eigen::MatrixXd C = RandomMatrix(&rng, n, n, 1.0);
    const Eigen::MatrixXd Q = C.transpose() * C + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd D = RandomMatrix(&rng, m, m, 1.0);
    const Eigen::MatrixXd R = D.transpose() * D + 0.1 * Eigen::MatrixXd::Identity(m, m);
    const CareSolution s = SolveCare(A, B, Q, R);
    EXPECT_LT(CareResidualRelative(A, B, Q, R, s.P), 1e-9) << "trial " << trial;
    EXPECT_LT(SpectralAbscissa(A - B * s.K), 0.0) << "trial " << trial;
    EXPECT_TRUE(s.K.isApprox(R.ldlt().solve(B.transpose() * s.P), 1e-9));
  }
}

TEST(CareTest, LyapunovSolutionSatisfiesEquation) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 8;
    // Hurwitz A: shift a random matrix left of its spectral abscissa.
    Eigen::MatrixXd A = RandomMatrix(&rng, n, n, 1.0);
    A -= (SpectralAbscissa(A) + 0.5) * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd G = RandomMatrix(&rng, n, n, 1.0);
    const Eigen::MatrixXd M = G * G.transpose();
    const Eigen::MatrixXd X = SolveLyapunov(A, M);
    const Eigen::MatrixXd residual = A.transpose() * X + X * A + M;
    EXPECT_LT(residual.norm(), 1e-10 * (1.0 + M.norm() + 2.0 * A.norm() * X.norm()));
    // For Hurwitz A and M >= 0 the solution is positive semi-definite.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(X).eigenvalues().minCoeff(), -1e-9);
  }
}

TEST(CareTest, LyapunovRejectsSingularEquation) {
  // Eigenvalues +1 and -1 sum to zero: no unique solution.
  Eigen::MatrixXd A(2, 2);
  A << 1, 0, 0, -1;
  EXPECT_THROW(SolveLyapunov(A, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
  EXPECT_THROW(SolveLyapunov(A, Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
}

// Returns the message SolveCare throws with, or "" when it does not throw.
std::string CareError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  try {
    SolveCare(A, B, Q, R);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CareTest, BadInputNamesTheProblem) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_NE(CareError(Eigen::MatrixXd::Zero(2, 3), b, I2, r).find("A must be square"),
            std::string::npos);
  EXPECT_NE(CareError(I2, Eigen::MatrixXd::Ones(3, 1), I2, r).find("B must have 2 rows"),
            std::string::npos);
  EXPECT_NE(CareError(I2, b, Eigen::MatrixXd::Identity(3, 3), r).find("Q must be"),
            std::string::npos);
  EXPECT_NE(CareError(I2, b, I2, Eigen::MatrixXd::Identity(2, 2)).find("R must be 1 x 1"),
            std::string::npos);
  EXPECT_NE(CareError(I2, b, I2, -r).find("R is not positive definite"), std::string::npos);
  Eigen::MatrixXd q_asym = I2;
  q_asym(0, 1) = 1.0;
  EXPECT_NE(CareError(I2, b, q_asym, r).find("Q is not symmetric"), std::string::npos);
  Eigen::MatrixXd a_nan = I2;
  a_nan(1, 1) = std::nan("");
  EXPECT_NE(CareError(a_nan, b, I2, r).find("A has a non-finite"), std::string::npos);
}

TEST(CareTest, NoStabilisingSolutionIsReported) {
  // Unstable and uncontrollable: x' = x, B = 0.
  EXPECT_NE(CareError(Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1),
                      Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1))
                .find("not stabilisable"),
            std::string::npos);
  // Integrator with no state weight: the mode at 0 is undetectable.
  EXPECT_NE(CareError(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                      Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1))
                .find("imaginary axis"),
            std::string::npos);
}

TEST(CareTest, SpectralAbscissaIsLargestRealPart) {
  Eigen::MatrixXd M(3, 3);
  M << -1, 5, 0, 0, -2, 0, 0, 0, 0.25;
  EXPECT_DOUBLE_EQ(SpectralAbscissa(M), 0.25);
  Eigen::MatrixXd rot(2, 2);
  rot << -0.5, 2, -2, -0.5;  // eigenvalues -0.5 +- 2i
  EXPECT_NEAR(SpectralAbscissa(rot), -0.5, 1e-12);
}

}  // namespace
}  // namespace hexsim::fsw
