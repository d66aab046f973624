# What moves Table I (scenarios/paper/table1_as_flown.yaml): the as-flown flight again
# with one more cause of error each, physical causes the report leaves unmeasured, and
# the report's own 12-state filter (no thrust-scale state: its k_F constant for the
# flight) with three calibrations of that constant. docs/paper_table1.md gives the
# figures and what they show.
name: table1_sensitivity
description: Table I as flown, one more error cause per point, 4 seeds each.
scenarios: [table1_as_flown.yaml]
seeds: [1, 4]
points:
  as_flown: {}
  # the room's air: the vehicle's own downwash recirculating in a closed room
  gusts_0_3_m_s: {environment.gust_std_m_s: 0.3}
  gusts_0_5_m_s: {environment.gust_std_m_s: 0.5, environment.gust_tau_s: 3.0}
  # hovering 0.5 m above the floor, within 2 rotor diameters of it
  ground_effect: {environment.ground_effect: true}
  # a frame that shakes three times as much as the simulated one
  vibration_x3: {imu.acc_vibration_m_s2_per_unit2: 4.5e-5}
  # the vehicle differs from hexfsw's configuration
  vehicle_k_F_minus_5pct: {vehicle.k_F: 0.0001615}
  vehicle_lambda_1_x3: {vehicle.lambda_1: 0.0003}
  one_motor_5pct_weak: {vehicle.motor_thrust_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 0.95]}
  com_offset_1_cm: {vehicle.com_offset_flu_m: [0.01, 0.01, 0.0]}
  # the report's filter, eq. (18): no thrust-scale state, k_F a constant of the flight,
  # calibrated at the pack's nominal voltage, at the flight's mean (hexfsw's own thrust
  # scale averaged over the as-flown hover, 1.045, seeds 1-4) or at take-off's full pack
  # (its thrust scale at take-off, 1.104)
  report_filter_k_F_nominal:
    fsw.estimator.P0_diag: &p0 [0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.003, 0.003, 0.01, 0.0001, 0.0001, 0.0001, 1e-12, 1e-12, 1e-12]
    fsw.estimator.Q_diag_psd: &q [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-07, 1e-07, 1e-07, 0.0, 0.0, 0.0]
  report_filter_k_F_flight_mean:
    fsw.estimator.P0_diag: *p0
    fsw.estimator.Q_diag_psd: *q
    fsw.vehicle.k_F_N_per_unit2: 0.0001777
  report_filter_k_F_full_pack:
    fsw.estimator.P0_diag: *p0
    fsw.estimator.Q_diag_psd: *q
    fsw.vehicle.k_F_N_per_unit2: 0.0001877
metrics: [estimation.n.std, estimation.e.std, estimation.d.std, estimation.psi.std,
          estimation.u.std, estimation.v.std, estimation.w.std,
          tracking.n.std, tracking.e.std, tracking.d.std, tracking.psi.std, final.upright]
