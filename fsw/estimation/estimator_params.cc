#include "fsw/estimation/estimator_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hexsim::fsw {
namespace {

// Throws the one error type of this file, naming the field and its value.
[[noreturn]] void Fail(const std::string& field, double value, const char* rule) {
  std::ostringstream msg;
  msg << "EstimatorParams." << field << " = " << value << ": must be " << rule;
  throw std::invalid_argument(msg.str());
}

void RequirePositive(const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) Fail(field, value, "finite and > 0");
}

void RequireNonNegative(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) Fail(field, value, "finite and >= 0");
}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) Fail(field, value, "finite");
}

// Checks each entry of a vector parameter, naming the entry as field[i].
template <typename Vec, typename Check>
void RequireEach(const std::string& field, const Vec& v, Check check) {
  for (int i = 0; i < v.size(); ++i) check(field + "[" + std::to_string(i) + "]", v[i]);
}

}  // namespace

void ValidateEstimatorParams(const EstimatorParams& p) {
  // Vehicle model.
  RequirePositive("mass_kg", p.mass_kg);
  RequirePositive("gravity_m_s2", p.gravity_m_s2);
  RequirePositive("k_F_N_per_unit2", p.k_F_N_per_unit2);
  RequireNonNegative("lambda1_x_N_per_unit_m_s", p.lambda1_x_N_per_unit_m_s);
  RequireNonNegative("lambda1_y_N_per_unit_m_s", p.lambda1_y_N_per_unit_m_s);
  RequireFinite("alpha_x_m_s2", p.alpha_x_m_s2);
  RequireFinite("alpha_y_m_s2", p.alpha_y_m_s2);
  RequirePositive("k_m_per_s", p.k_m_per_s);

  // Filter tuning: initial and measurement variances positive, PSDs non-negative.
  RequireEach("P0_diag", p.P0_diag, RequirePositive);
  RequireEach("Q_diag_psd", p.Q_diag_psd, RequireNonNegative);
  RequireEach("G_diag_psd", p.G_diag_psd, RequireNonNegative);
  RequireEach("R_acc_var_m2_s4", p.R_acc_var_m2_s4, RequirePositive);
  RequireEach("R_cam_var", p.R_cam_var, RequirePositive);
  RequireEach("gyro_bias_init_rad_s", p.gyro_bias_init_rad_s, RequireFinite);
  if (p.substeps < 1 || p.substeps > 1000) Fail("substeps", p.substeps, "in [1, 1000]");

  // Delayed updates.
  RequireNonNegative("max_delay_s", p.max_delay_s);
  RequirePositive("imu_period_min_s", p.imu_period_min_s);
  if (p.max_delay_s / p.imu_period_min_s > 100000.0) {
    Fail("max_delay_s", p.max_delay_s, "at most 100000 * imu_period_min_s");
  }
  if (p.max_cameras_in_horizon < 1 || p.max_cameras_in_horizon > 100000) {
    Fail("max_cameras_in_horizon", p.max_cameras_in_horizon, "in [1, 100000]");
  }
  RequireNonNegative("camera_future_tolerance_s", p.camera_future_tolerance_s);

  // Robustness.
  RequirePositive("imu_hiccup_threshold_s", p.imu_hiccup_threshold_s);
  RequirePositive("imu_gap_max_s", p.imu_gap_max_s);
  if (p.imu_gap_max_s < p.imu_hiccup_threshold_s) {
    Fail("imu_gap_max_s", p.imu_gap_max_s, ">= imu_hiccup_threshold_s");
  }
  if (p.imu_gap_max_s > 1000.0 * p.imu_hiccup_threshold_s) {
    Fail("imu_gap_max_s", p.imu_gap_max_s, "<= 1000 * imu_hiccup_threshold_s");
  }
  RequireNonNegative("acc_gate_chi2", p.acc_gate_chi2);
  RequireNonNegative("cam_gate_chi2", p.cam_gate_chi2);
  if (p.cam_gate_max_consecutive < 0) {
    Fail("cam_gate_max_consecutive", p.cam_gate_max_consecutive, ">= 0");
  }

  // Start-up.
  if (p.init_camera_fixes < 1 || p.init_camera_fixes > 1000) {
    Fail("init_camera_fixes", p.init_camera_fixes, "in [1, 1000]");
  }
  if (p.init_average_samples < 1 || p.init_average_samples > 100000) {
    Fail("init_average_samples", p.init_average_samples, "in [1, 100000]");
  }
}

}  // namespace hexsim::fsw
