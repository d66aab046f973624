name: motor_failure_fly_on
description: >
  Hover at 1 m; at t = 12 s motor 3 stops for good. A hexacopter can balance roll,
  pitch and yaw on motors 1, 2, 4, 5 (about 170 units each) with motor 6 near idle,
  so a robust attitude loop keeps flying; the hover may degrade but the estimate
  must not diverge.
duration_s: 30
seed: 9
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
  - {type: motor_failure, t_s: 12.0, motor: 3}
metrics:
  start_s: 8
expect:
  estimation.n.std: {max: 0.3}
  estimation.e.std: {max: 0.3}
  estimation.d.std: {max: 0.3}
  tracking.n.samples: {min: 900}
