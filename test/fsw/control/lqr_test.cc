// Tests of fsw/control/lqr.cc: the eq. (29) model, the gains against the closed form of
// decoupled double integrators, the integrator augmentation and weight validation.
#include "fsw/control/lqr.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

TEST(LqrTest, Eq29ModelStructure) {
  Eigen::MatrixXd A, B;
  Eq29Model(false, &A, &B);
  ASSERT_EQ(A.rows(), 7);
  ASSERT_EQ(B.cols(), 4);
  Eigen::MatrixXd A_expected = Eigen::MatrixXd::Zero(7, 7);
  A_expected.block<3, 3>(0, 3).setIdentity();
  Eigen::MatrixXd B_expected = Eigen::MatrixXd::Zero(7, 4);
  B_expected.block<3, 3>(3, 0).setIdentity();
  B_expected(6, 3) = 1.0;
  EXPECT_EQ(A, A_expected);
  EXPECT_EQ(B, B_expected);
  Eq29Model(true, &A, &B);
  ASSERT_EQ(A.rows(), 10);
  EXPECT_EQ(Eigen::Matrix3d(A.block<3, 3>(7, 0)), Eigen::Matrix3d::Identity());
  EXPECT_EQ(Eigen::MatrixXd(B.bottomRows<3>()), Eigen::MatrixXd::Zero(3, 4));
}

TEST(LqrTest, GainsAreDecoupledDoubleIntegrators) {
  // Per axis x'' = u with weights qp, qv, r: k_p = sqrt(qp/r), k_v = sqrt(qv/r + 2 k_p);
  // heading psi' = u: k = sqrt(q_psi / r_psi).
  LqrWeights w;
  w.q_pos_per_m2 = Eigen::Vector3d(4.0, 9.0, 16.0);
  w.q_vel_per_m2_s2 = Eigen::Vector3d(1.0, 2.0, 0.0);
  w.r_acc_per_m2_s4 = Eigen::Vector3d(1.0, 0.5, 2.0);
  w.q_psi_per_rad2 = 3.0;
  w.r_psi_rate_per_rad2_s2 = 0.75;
  const LqrDesign d = DesignLqr(w);
  const Eigen::MatrixXd& K = d.care.K;
  ASSERT_EQ(K.rows(), 4);
  ASSERT_EQ(K.cols(), 7);
  for (int i = 0; i < 3; ++i) {
    const double kp = std::sqrt(w.q_pos_per_m2[i] / w.r_acc_per_m2_s4[i]);
    const double kv = std::sqrt(w.q_vel_per_m2_s2[i] / w.r_acc_per_m2_s4[i] + 2.0 * kp);
    EXPECT_NEAR(K(i, i), kp, 1e-9) << i;
    EXPECT_NEAR(K(i, 3 + i), kv, 1e-9) << i;
    for (int j = 0; j < 7; ++j) {
      if (j != i && j != 3 + i) {
        EXPECT_NEAR(K(i, j), 0.0, 1e-9) << i << "," << j;
      }
    }
  }
  EXPECT_NEAR(K(3, 6), std::sqrt(3.0 / 0.75), 1e-9);
  EXPECT_LT(SpectralAbscissa(d.A - d.B * K), 0.0);
}

TEST(LqrTest, IntegratorDesignIsStable) {
  LqrWeights w;
  w.use_integrator = true;
  const LqrDesign d = DesignLqr(w);
  ASSERT_EQ(d.care.K.cols(), 10);
  EXPECT_LT(SpectralAbscissa(d.A - d.B * d.care.K), 0.0);
  // The integral gain pushes against a positive error integral.
  for (int i = 0; i < 3; ++i) EXPECT_GT(d.care.K(i, 7 + i), 0.0);
  EXPECT_LT(d.care.residual_relative, 1e-9);
}

// Returns the message of DesignLqr's std::invalid_argument, or "".
std::string DesignError(const LqrWeights& w) {
  try {
    DesignLqr(w);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(LqrTest, BadWeightsNameTheField) {
  LqrWeights w;
  w.q_pos_per_m2[2] = 0.0;
  EXPECT_NE(DesignError(w).find("LqrWeights.q_pos_per_m2[2]"), std::string::npos);
  w = LqrWeights();
  w.r_psi_rate_per_rad2_s2 = -1.0;
  EXPECT_NE(DesignError(w).find("LqrWeights.r_psi_rate_per_rad2_s2"), std::string::npos);
  w = LqrWeights();
  w.q_vel_per_m2_s2[0] = std::nan("");
  EXPECT_NE(DesignError(w).find("LqrWeights.q_vel_per_m2_s2[0]"), std::string::npos);
  // Integral weights only matter (and must be > 0) with the integrator.
  w = LqrWeights();
  w.q_int_per_m2_s2 = Eigen::Vector3d::Zero();
  EXPECT_EQ(DesignError(w), "");
  w.use_integrator = true;
  EXPECT_NE(DesignError(w).find("LqrWeights.q_int_per_m2_s2[0]"), std::string::npos);
}

}  // namespace
}  // namespace hexsim::fsw
