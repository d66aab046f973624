# The regression hover on a thousand vehicles that differ from hexfsw's configuration
# (which stays the shipped one), each seed its own vehicle, pack, IMU and link: the
# robustness dispersions (scenarios/robustness/) drawn at random instead of at their
# corners. hexsim sweep scenarios/sweeps/hover_dispersed.sweep.yaml --out DIR --jobs 2
name: hover_dispersed
description: >
  Mass and k_F +-10 % (uniform), each motor's thrust 2 % (1 sigma), the pack from 70 % to
  full charge with its internal resistance +-30 %, the IMU's noise densities and turn-on
  biases 0.5-2 x, the Ground Station's processing delay 0.1 +- 0.03 s and link delay
  mean 0.19 +- 0.04 s, a 0.3 m/s (1 sigma) steady wind and a random heading.
scenarios: [../regression/hover.yaml]
runs: 1000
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
metrics:
  - tracking.n.std
  - tracking.e.std
  - tracking.d.std
  - tracking.n.mean
  - tracking.e.mean
  - tracking.d.mean
  - estimation.n.std
  - estimation.e.std
  - estimation.d.std
  - nees.position.mean
  - counts.camera_gated_streak
  - modes.failsafe
acceptance: {min_success_rate: 0.95}
worst: {count: 3, by: tracking.n.std}
run_timeout_s: 120
