name: line_10s
description: >
  A short flight for tuning studies: take off from the floor at the south of the room
  to 1 m, then a smooth 1.5 m line north at up to 0.8 m/s and hold the end. Ten
  seconds of flight, so a study's trials are cheap; the climb, the line's start and
  stop and the hold all weigh on the tracking error from 3 s on.
duration_s: 10
seed: 1
initial:
  position_ned_m: [-0.75, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 0.5}
      - {type: smooth_line, end_ned_m: [0.75, 0.0, -1.0], max_speed_m_s: 0.8,
         max_accel_m_s2: 0.8, hover_before_s: 0.5, hover_after_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 3
expect:
  modes.failsafe: {max: 0}
  tracking.n.samples: {min: 150}
