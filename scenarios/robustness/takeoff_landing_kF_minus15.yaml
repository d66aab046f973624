name: takeoff_landing_kF_minus15
description: >
  The regression takeoff_landing flight (takeoff_landing.yaml) on a vehicle that differs
  from hexfsw's configuration: thrust coefficient k_F 15 % below the configured 0.00017.
  hexfsw flies it with its shipped configuration: no failsafe, no run of gated camera
  fixes, estimation within 1.5 x the matched vehicle's, a consistent filter (NEES).
duration_s: 30
seed: 14
initial:
  position_ned_m: [0.5, -0.5, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 8.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 2
vehicle: {k_F: 0.0001445}
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  tracking.n.samples: {min: 300, max: 500}
  estimation.n.std: {max: 0.037}   # 1.5 x the matched vehicle's 0.0248
  estimation.e.std: {max: 0.038}   # 1.5 x the matched vehicle's 0.0255
  estimation.d.std: {max: 0.032}   # 1.5 x the matched vehicle's 0.0216
  modes.failsafe: {max: 0}
  counts.camera_gated_streak: {max: 2}
  nees.position.in_95: {min: 0.8}
  nees.position.mean: {max: 6.0}
  nees.velocity.in_95: {min: 0.7}
  touchdown.climb_after_contact_m: {max: 0.003}
  touchdown.idle_after_contact_s: {max: 0.5}
  touchdown.height_at_idle_m: {max: 0.02}
