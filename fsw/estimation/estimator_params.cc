#include "fsw/estimation/estimator_params.h"

#include "bridge/wire/check.h"

namespace hexsim::fsw {

void ValidateEstimatorParams(const EstimatorParams& p) {
  // Vehicle model.
  RequireFinitePositive(p.mass_kg, "EstimatorParams.mass_kg");
  RequireFinitePositive(p.gravity_m_s2, "EstimatorParams.gravity_m_s2");
  RequireFinitePositive(p.k_F_N_per_unit2, "EstimatorParams.k_F_N_per_unit2");
  RequireFiniteNonNegative(p.lambda1_x_N_per_unit_m_s, "EstimatorParams.lambda1_x_N_per_unit_m_s");
  RequireFiniteNonNegative(p.lambda1_y_N_per_unit_m_s, "EstimatorParams.lambda1_y_N_per_unit_m_s");
  RequireFinite(p.alpha_x_m_s2, "EstimatorParams.alpha_x_m_s2");
  RequireFinite(p.alpha_y_m_s2, "EstimatorParams.alpha_y_m_s2");
  RequireFinitePositive(p.k_m_per_s, "EstimatorParams.k_m_per_s");

  // Filter tuning: initial and measurement variances positive, PSDs non-negative.
  RequireEach(p.P0_diag, "EstimatorParams.P0_diag", RequireFinitePositive);
  RequireEach(p.Q_diag_psd, "EstimatorParams.Q_diag_psd", RequireFiniteNonNegative);
  RequireEach(p.G_diag_psd, "EstimatorParams.G_diag_psd", RequireFiniteNonNegative);
  RequireEach(p.R_acc_var_m2_s4, "EstimatorParams.R_acc_var_m2_s4", RequireFinitePositive);
  RequireEach(p.R_cam_var, "EstimatorParams.R_cam_var", RequireFinitePositive);
  RequireEach(p.gyro_bias_init_rad_s, "EstimatorParams.gyro_bias_init_rad_s", RequireFinite);
  RequireWithin(p.substeps, 1, 1000, "EstimatorParams.substeps");

  // Delayed updates.
  RequireFiniteNonNegative(p.max_delay_s, "EstimatorParams.max_delay_s");
  RequireFinitePositive(p.imu_period_min_s, "EstimatorParams.imu_period_min_s");
  if (p.max_delay_s / p.imu_period_min_s > 100000.0) {
    ThrowFieldError("EstimatorParams.max_delay_s", "at most 100000 * imu_period_min_s", p.max_delay_s);
  }
  RequireWithin(p.max_cameras_in_horizon, 1, 100000, "EstimatorParams.max_cameras_in_horizon");
  RequireFiniteNonNegative(p.camera_future_tolerance_s, "EstimatorParams.camera_future_tolerance_s");

  // Robustness.
  RequireFinitePositive(p.imu_hiccup_threshold_s, "EstimatorParams.imu_hiccup_threshold_s");
  RequireFinitePositive(p.imu_gap_max_s, "EstimatorParams.imu_gap_max_s");
  if (p.imu_gap_max_s < p.imu_hiccup_threshold_s) {
    ThrowFieldError("EstimatorParams.imu_gap_max_s", ">= imu_hiccup_threshold_s", p.imu_gap_max_s);
  }
  if (p.imu_gap_max_s > 1000.0 * p.imu_hiccup_threshold_s) {
    ThrowFieldError("EstimatorParams.imu_gap_max_s", "<= 1000 * imu_hiccup_threshold_s", p.imu_gap_max_s);
  }
  RequireFiniteNonNegative(p.acc_gate_chi2, "EstimatorParams.acc_gate_chi2");
  RequireFiniteNonNegative(p.cam_gate_chi2, "EstimatorParams.cam_gate_chi2");

  RequireWithin(p.thrust_scale_min, 0.1, 1.0, "EstimatorParams.thrust_scale_min");
  RequireWithin(p.thrust_scale_max, 1.0, 10.0, "EstimatorParams.thrust_scale_max");

  // Start-up.
  RequireWithin(p.init_camera_fixes, 1, 1000, "EstimatorParams.init_camera_fixes");
  RequireWithin(p.init_average_samples, 1, 100000, "EstimatorParams.init_average_samples");
}

}  // namespace hexsim::fsw
