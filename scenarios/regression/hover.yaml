name: hover
description: >
  Take off from the floor at the room centre to 1 m and hover there for 25 s with
  the 10 Hz camera, the report's 0.1 s processing + 0.19 +- 0.06 s link delay and
  0.02 m / 0.017 rad noise. Shows the estimator and the LQR hold the hover to a few
  centimetres; a diverging estimate or a controller that cannot hold 1 m fails.
duration_s: 30
seed: 3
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
metrics:
  start_s: 8
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.04}
  estimation.e.std: {max: 0.04}
  estimation.d.std: {max: 0.03}
  tracking.n.samples: {min: 900}
  counts.camera_fused: {min: 200}
