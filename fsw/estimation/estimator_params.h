// Parameters of the hexfsw extended Kalman filter (report Section II-C). This is the
// one place they are declared; hexfsw's config loader fills this struct from
// fsw/config/default.yaml and logs the effective values.
#pragma once

#include <Eigen/Core>

#include "bridge/schema/schema.h"

namespace hexsim::fsw {

/// Which accelerometer measurement model the IMU update uses.
enum class AccelModel {
  /// Eq. (21)-(22): body x/y specific force is the rotor drag -lambda_1/m (sum omega) u,v
  /// plus the predetermined biases alpha_x, alpha_y and the bias states; in the air (not held on the floor)
  /// acc_z measures the thrust per mass, -s k_F (sum omega^2) / m (docs/estimator.md).
  kRotorDrag,
  /// The "traditional" model of the report's Section II-C2 and of Beard and McLain [4]:
  /// the vehicle's linear acceleration is taken as zero, so the three body accelerometers
  /// measure rotated gravity, f_body = (g sin theta, -g cos theta sin phi,
  /// -g cos theta cos phi) (+ the biases on x and y). All three axes are used
  /// because the k_b axis alone has a zero gradient in phi and theta at level attitude
  /// and could not correct them.
  kTraditional,
};

/// How the prediction turns the six motor values of the input into rotor speeds omega.
enum class MotorModel {
  /// The reported motor setpoints are used directly as omega (the report's choice).
  kSetpointIsSpeed,
  /// Eq. (15): omega' = k_m (omega_des - omega), integrated exactly between samples with
  /// the setpoint held; the filter keeps omega as an internal, buffered quantity.
  kFirstOrderLag,
};

/// Every constant the estimator uses. Variances are in SI units squared; "psd" entries
/// are continuous-time power spectral densities (unit^2 * s) as eq. (17) integrates them.
struct EstimatorParams {
  // --- vehicle model, eq. (11), (21)-(22) ---
  double mass_kg = 2.0;                       ///< vehicle mass m
  double gravity_m_s2 = 9.81;                 ///< g
  double k_F_N_per_unit2 = 0.00017;           ///< thrust per omega^2, omega in motor units
  double lambda1_x_N_per_unit_m_s = 0.0001;   ///< rotor drag along body x (report lam1x)
  double lambda1_y_N_per_unit_m_s = 0.0001;   ///< rotor drag along body y (report lam1y)
  double alpha_x_m_s2 = 0.0;                  ///< predetermined accel bias, body x, eq. (21)
  double alpha_y_m_s2 = 0.0;                  ///< predetermined accel bias, body y, eq. (21)
  MotorModel motor_model = MotorModel::kSetpointIsSpeed;  ///< setpoints -> omega
  double k_m_per_s = 20.0;                    ///< eq. (15) motor rate (kFirstOrderLag only)

  // --- filter tuning, eq. (17), (21), (23) ---
  /// Initial covariance diagonal P0, state order [n e d u v w phi theta psi bx by bz s ax
  /// ay] (s: the thrust scale, whose initial value is 1; ax, ay: the accelerometer x/y
  /// biases beyond alpha_x, alpha_y, initially 0).
  Eigen::Matrix<double, 15, 1> P0_diag =
      (Eigen::Matrix<double, 15, 1>() << 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.003, 0.003,
       0.01, 1e-4, 1e-4, 1e-4, 0.01, 0.01, 0.01).finished();
  /// Process noise PSD diagonal Q (same order). The report left all but the bias entries
  /// 0; the velocity entries stand for the accelerations the model leaves out (wind, a
  /// moved centre of mass, drag beyond eq. (3)), the thrust-scale entry lets s follow a
  /// battery's sag, the accelerometer-bias entries are the bias random walk.
  Eigen::Matrix<double, 15, 1> Q_diag_psd =
      (Eigen::Matrix<double, 15, 1>() << 0, 0, 0, 3e-3, 3e-3, 3e-3, 0, 0, 0, 1e-7, 1e-7, 1e-7,
       1e-5, 2.5e-7, 2.5e-7).finished();
  /// Input noise PSD diagonal G, order [p q r m1..m6]: (rad/s)^2 s and unit^2 s.
  Eigen::Matrix<double, 9, 1> G_diag_psd =
      (Eigen::Matrix<double, 9, 1>() << 2e-5, 2e-5, 2e-5, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1)
          .finished();
  /// Accelerometer noise variances, body x, y, z [(m/s^2)^2] (z: in the air, or kTraditional).
  Eigen::Vector3d R_acc_var_m2_s4 = Eigen::Vector3d(0.05, 0.05, 0.05);
  /// Camera noise variances for n, e, d [m^2] and psi [rad^2], eq. (23).
  Eigen::Vector4d R_cam_var = Eigen::Vector4d(4e-4, 4e-4, 4e-4, 2.89e-4);
  /// Initial gyro bias estimate (used when init_gyro_bias_from_mean is false) [rad/s].
  Eigen::Vector3d gyro_bias_init_rad_s = Eigen::Vector3d::Zero();
  /// Euler sub-steps per prediction interval (the report's hard-coded 10 and 5).
  int substeps = 10;
  AccelModel accel_model = AccelModel::kRotorDrag;  ///< IMU update model

  // --- delayed camera updates ---
  /// true: rewind to t_img, fuse, re-predict (Fig. 5); false: fuse on arrival (Fig. 4).
  bool delay_compensation = true;
  /// Oldest camera age (now - t_img) that can still be fused; older ones are dropped.
  double max_delay_s = 0.6;
  /// Shortest IMU period expected; with max_delay_s it sizes the history ring buffer.
  double imu_period_min_s = 0.02;
  /// Most camera measurements kept inside the horizon for replay (fused or pending).
  int max_cameras_in_horizon = 32;
  /// A camera stamped later than now by more than this is rejected; up to it, it waits
  /// (pending) and is fused at its own time when the IMU stream passes it.
  double camera_future_tolerance_s = 0.05;

  // --- robustness ---
  /// IMU interval above this is a hiccup (the report's 0.07 s): counted, and predicted
  /// with proportionally more sub-steps so no sub-step exceeds this / substeps.
  double imu_hiccup_threshold_s = 0.07;
  /// IMU interval above this loses the filter: it returns to uninitialised and waits
  /// for a new camera fix (dead reckoning across such a gap is meaningless).
  double imu_gap_max_s = 1.0;
  /// Chi-square gate on the accelerometer innovation's squared Mahalanobis distance
  /// (2 dof rotor-drag, 3 dof traditional); 0 disables gating. Default: p = 1e-4, 3 dof.
  double acc_gate_chi2 = 21.1;
  /// Chi-square gate on the 4-dof camera innovation; 0 disables. Default: p = 1e-4.
  double cam_gate_chi2 = 23.5;

  /// The thrust-scale state is kept inside [thrust_scale_min, thrust_scale_max]: a
  /// vehicle outside it is not one this configuration can fly.
  double thrust_scale_min = 0.5;
  double thrust_scale_max = 2.0;

  // --- start-up ---
  /// Camera fixes averaged (position, circular mean of heading) for initialisation.
  int init_camera_fixes = 1;
  /// Latest IMU samples averaged for the initial attitude (and gyro bias).
  int init_average_samples = 20;
  /// true: initial gyro bias = mean gyro over those samples (vehicle at rest before the
  /// first fix); false: gyro_bias_init_rad_s.
  bool init_gyro_bias_from_mean = true;
};

/// Checks every field of `params` for a finite, in-range value (positive masses, rates,
/// periods and variances; non-negative PSDs and gates; max_delay_s >= 0; substeps >= 1;
/// imu_gap_max_s >= imu_hiccup_threshold_s > 0); throws hexsim::InputError whose
/// message names the first offending field and its value.
void ValidateEstimatorParams(const EstimatorParams& params);

/// The schema of EstimatorParams (bridge/schema/schema.h): keys and ranges. The vehicle
/// constants are not in it; they are copied in from the flight software's `vehicle`.
template <class V>
void VisitParams(V& v, EstimatorParams& x) {
  v.Nums("P0_diag", x.P0_diag, 0, 1e6);
  v.Nums("Q_diag_psd", x.Q_diag_psd, 0, 1e6);
  v.Nums("G_diag_psd", x.G_diag_psd, 0, 1e6);
  v.Nums("R_acc_var_m2_s4", x.R_acc_var_m2_s4, 1e-12, 1e6);
  v.Nums("R_cam_var", x.R_cam_var, 1e-12, 1e6);
  v.Num("alpha_x_m_s2", x.alpha_x_m_s2, -5, 5);
  v.Num("alpha_y_m_s2", x.alpha_y_m_s2, -5, 5);
  v.Nums("gyro_bias_init_rad_s", x.gyro_bias_init_rad_s, -1, 1);
  v.Int("substeps", x.substeps, 1, 1000);
  v.Choice("accel_model", x.accel_model,
           schema::Choices<AccelModel>{{"rotor_drag", AccelModel::kRotorDrag},
                                       {"traditional", AccelModel::kTraditional}});
  v.Choice("motor_model", x.motor_model,
           schema::Choices<MotorModel>{{"setpoint", MotorModel::kSetpointIsSpeed},
                                       {"first_order", MotorModel::kFirstOrderLag}});
  v.Bool("delay_compensation", x.delay_compensation);
  v.Num("max_delay_s", x.max_delay_s, 0, 5);
  v.Num("imu_period_min_s", x.imu_period_min_s, 0.001, 1);
  v.Int("max_cameras_in_horizon", x.max_cameras_in_horizon, 1, 10000);
  v.Num("camera_future_tolerance_s", x.camera_future_tolerance_s, 0, 5);
  v.Num("imu_hiccup_threshold_s", x.imu_hiccup_threshold_s, 0.001, 10);
  v.Num("imu_gap_max_s", x.imu_gap_max_s, 0.001, 100);
  v.Num("acc_gate_chi2", x.acc_gate_chi2, 0, 1e9);
  v.Num("cam_gate_chi2", x.cam_gate_chi2, 0, 1e9);
  v.Num("thrust_scale_min", x.thrust_scale_min, 0.1, 1);
  v.Num("thrust_scale_max", x.thrust_scale_max, 1, 10);
  v.Int("init_camera_fixes", x.init_camera_fixes, 1, 1000);
  v.Int("init_average_samples", x.init_average_samples, 1, 10000);
  v.Bool("init_gyro_bias_from_mean", x.init_gyro_bias_from_mean);
}

}  // namespace hexsim::fsw
