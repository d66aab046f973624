# Is the shipped LQR the best one for vehicles that differ from hexfsw's configuration?
# hexsim tune scenarios/tuning/lqr_shipped.tune.yaml --out DIR --jobs 2
name: lqr_shipped
description: >
  The shipped LQR weights (fsw/config/default.yaml) searched within a factor of four
  either way, each trial on four seeds of the 10 s line, the regression hover (30 s)
  and the regression figure-eight (40 s, 1 m/s), with the real-vehicle dispersions
  of scenarios/sweeps/hover_dispersed.sweep.yaml (mass and k_F +-10 %, each motor 2 %,
  the pack 70-100 % charged, IMU noise and biases 0.5-2 x, the link's delays, a
  0.3 m/s wind, a random heading); the regression flights keep their expect bounds, so
  a tuning that breaks one pays the failure penalty. The best and the shipped tuning
  then fly twenty fresh seeds of each flight.
parameters:
  control.lqr.q_pos_per_m2: {scale: [0.25, 4]}
  control.lqr.q_vel_per_m2_s2: {scale: [0.25, 4]}
  control.lqr.q_int_per_m2_s2: {scale: [0.25, 4]}
  control.lqr.r_acc_per_m2_s4: {scale: [0.25, 4]}
evaluation:
  scenarios: [line_10s.yaml, ../regression/hover.yaml, ../regression/figure8.yaml]
  seeds: [1, 4]
  dispersions:
    vehicle.mass_kg: {uniform: {scale: [0.9, 1.1]}}
    vehicle.k_F: {uniform: {scale: [0.9, 1.1]}}
    vehicle.motor_thrust_scale: {normal: {mean: 1.0, std: 0.02, truncate: [0.9, 1.1]}}
    battery.initial_soc: {uniform: [0.7, 1.0]}
    battery.internal_resistance_ohm: {uniform: {scale: [0.7, 1.3]}}
    imu.gyro_noise_density_rad_s_rt_hz: {uniform: {scale: [0.5, 2.0]}}
    imu.acc_noise_density_m_s2_rt_hz: {uniform: {scale: [0.5, 2.0]}}
    imu.gyro_bias_turn_on_std_rad_s: {uniform: {scale: [0.5, 2.0]}}
    imu.acc_bias_turn_on_std_m_s2: {uniform: {scale: [0.5, 2.0]}}
    ground_station.link.processing_delay_s: {normal: {mean: 0.1, std: 0.03, truncate: [0.02, 0.2]}}
    ground_station.link.downlink.mean_s: {normal: {mean: 0.19, std: 0.04, truncate: [0.08, 0.3]}}
    environment.wind_ned_m_s: {normal: {mean: 0.0, std: 0.3, truncate: [-0.9, 0.9]}}
    initial.psi_rad: {uniform: [-3.14, 3.14]}
  run_timeout_s: 120
validation:
  seeds: [1001, 1020]
objective:
  metric: tracking.position.rms
  statistic: mean
  failure_penalty: 1.0
constraints:
  min_success_rate: 0.75
  max_tilt_rad: 0.6
sampler: {kind: tpe, seed: 7, startup_trials: 8}
trials: 40
