name: smooth_line
description: >
  Take off at the south of the room, then a smooth 3 m line north at up to 0.8 m/s
  and a diagonal line back (east, up), each with a hover before and after. Shows
  the flatness feedforward tracking a moving reference.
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
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.12}
  tracking.e.std: {max: 0.08}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.04}
  estimation.e.std: {max: 0.04}
  estimation.u.std: {max: 0.08}
  estimation.v.std: {max: 0.08}
  tracking.n.samples: {min: 1100}
