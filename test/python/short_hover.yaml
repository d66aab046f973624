name: short_hover
description: >
  Arm at 0.5 s, climb towards 1 m and hover: a few seconds of closed loop for the tests
  of the Python module (test/python/), with every noise source of the default scenario.
duration_s: 5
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
  start_s: 3
expect:
  counts.camera_fused: {min: 20}
  estimation.d.std: {max: 0.05}
