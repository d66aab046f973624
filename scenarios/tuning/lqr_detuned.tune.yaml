# The LQR's position weights a twentieth of the shipped ones: can a small study find
# its way back? hexsim tune scenarios/tuning/lqr_detuned.tune.yaml --out DIR --jobs 2
name: lqr_detuned
description: >
  The LQR's position weights q_pos a twentieth of fsw/config/default.yaml's ([0.2, 0.2,
  0.3] instead of [4, 4, 6]): the vehicle lags the reference by tens of centimetres.
  Sixteen trials of two 10 s line flights each search the position, velocity and
  acceleration weights; the best and the start then fly ten fresh seeds each.
start:
  control.lqr.q_pos_per_m2: [0.2, 0.2, 0.3]
parameters:
  control.lqr.q_pos_per_m2: {scale: [0.5, 100]}     # times the detuned start, log-uniform
  control.lqr.q_vel_per_m2_s2: {scale: [0.2, 5]}
  control.lqr.r_acc_per_m2_s4: {scale: [0.2, 5]}
evaluation:
  scenarios: [line_10s.yaml]
  seeds: [1, 2]
  run_timeout_s: 120
validation:
  seeds: [101, 110]
objective:
  metric: tracking.position.rms
  statistic: mean
  failure_penalty: 1.0
constraints:
  min_success_rate: 0.5
  max_tilt_rad: 0.6
sampler: {kind: tpe, seed: 1, startup_trials: 6}
trials: 16
