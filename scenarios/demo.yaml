name: demo
description: >
  Take off from the south of the room, hover, fly a smooth 2 m line north at up to
  0.5 m/s, hover and land; 10 Hz camera with the report's delays and noise.
duration_s: 28
seed: 1
initial:
  position_ned_m: [-1.0, 0.0, 0.0]
  psi_rad: 0.0
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
  extern_switch: true
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 5.0}
      - {type: smooth_line, end_ned_m: [1.0, 0.0, -1.0], max_speed_m_s: 0.5,
         max_accel_m_s2: 0.5, hover_before_s: 1.0, hover_after_s: 3.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 5
expect:
  estimation.n.std: {max: 0.1}
  estimation.e.std: {max: 0.1}
  tracking.n.std: {max: 0.3}
render:
  view: chase
  size: [640, 480]
  fps: 30
