name: mocap_outage_long
description: >
  Hover at 1 m; at t = 12 s the MoCap loses the vehicle for 6 s: hold after 1 s,
  failsafe landing after 3 s, all on dead reckoning until the fixes return at 18 s.
  A robust estimator keeps the drift small enough to land near the hover point.
duration_s: 30
seed: 7
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
faults:
  - {type: mocap_outage, t_s: 12.0, duration_s: 6.0}
metrics:
  start_s: 8
expect:
  tracking.n.samples: {min: 150, max: 300}
  estimation.n.std: {max: 0.3}
  estimation.e.std: {max: 0.3}
  estimation.d.std: {max: 0.1}
