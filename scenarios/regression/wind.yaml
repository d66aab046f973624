name: wind
description: >
  Hover at 1 m in a 1.4 m/s constant wind from the south-west plus Gauss-Markov
  gusts (0.5 m/s std, 2 s correlation time). The wind acts through rotor drag, a
  body force the estimator's accelerometer model attributes to motion; shows the
  camera fusion and the LQR keep the hover within centimetres anyway.
duration_s: 30
seed: 15
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
environment:
  wind_ned_m_s: [1.0, 1.0, 0.0]
  gust_std_m_s: 0.5
  gust_tau_s: 2.0
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
expect:
  tracking.n.mean: {min: -0.1, max: 0.1}
  tracking.e.mean: {min: -0.1, max: 0.1}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.07}
  tracking.e.std: {max: 0.07}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.04}
  estimation.e.std: {max: 0.04}
  estimation.d.std: {max: 0.03}
  tracking.n.samples: {min: 900}
