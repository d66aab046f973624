name: hover_drag_double
description: >
  The regression hover flight (hover.yaml) on a vehicle that differs from hexfsw's
  configuration: rotor drag lambda_1 twice the configured 0.0001. hexfsw flies it with
  its shipped configuration: no failsafe, no run of gated camera fixes, estimation
  within 1.5 x the matched vehicle's, a consistent filter (NEES).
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
vehicle: {lambda_1: 0.0002}
expect:
  tracking.n.samples: {min: 900}
  counts.camera_fused: {min: 200}
  tracking.n.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.mean: {min: -0.05, max: 0.05}
  tracking.e.std: {max: 0.06}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.d.std: {max: 0.06}
  estimation.n.std: {max: 0.031}   # 1.5 x the matched vehicle's 0.0208
  estimation.e.std: {max: 0.038}   # 1.5 x the matched vehicle's 0.0255
  estimation.d.std: {max: 0.028}   # 1.5 x the matched vehicle's 0.0184
  modes.failsafe: {max: 0}
  counts.camera_gated_streak: {max: 2}
  nees.position.in_95: {min: 0.8}
  nees.position.mean: {max: 6.0}
  nees.velocity.in_95: {min: 0.7}
