name: smooth_line_drag_half
description: >
  The regression smooth_line flight (smooth_line.yaml) on a vehicle that differs from
  hexfsw's configuration: rotor drag lambda_1 half the configured 0.0001. hexfsw flies
  it with its shipped configuration: no failsafe, no run of gated camera fixes,
  estimation within 1.5 x the matched vehicle's, a consistent filter (NEES).
duration_s: 35
seed: 5
initial:
  position_ned_m: [-1.5, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3.0}
      - {type: smooth_line, end_ned_m: [1.5, 0.0, -1.0], max_speed_m_s: 0.8,
         max_accel_m_s2: 0.8, hover_before_s: 1.0, hover_after_s: 2.0}
      - {type: smooth_line, end_ned_m: [-1.0, 1.0, -1.5], max_speed_m_s: 0.8,
         max_accel_m_s2: 0.8, hover_before_s: 1.0, hover_after_s: 2.0}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
vehicle: {lambda_1: 0.00005}
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.12}
  tracking.e.std: {max: 0.08}
  tracking.d.std: {max: 0.04}
  tracking.n.samples: {min: 1100}
  estimation.n.std: {max: 0.035}   # 1.5 x the matched vehicle's 0.0236
  estimation.e.std: {max: 0.032}   # 1.5 x the matched vehicle's 0.0215
  estimation.d.std: {max: 0.025}   # 1.5 x the matched vehicle's 0.0167
  modes.failsafe: {max: 0}
  counts.camera_gated_streak: {max: 2}
  nees.position.in_95: {min: 0.8}
  nees.position.mean: {max: 6.0}
  nees.velocity.in_95: {min: 0.7}
