name: figure8
description: >
  Take off at the room centre, then a figure-eight of 1.5 m half length at 1 m/s,
  two laps, and hover. The most dynamic regression flight: tilt, rotor drag and
  the delayed camera fusion all matter.
duration_s: 40
seed: 13
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.2, max_climb_speed_m_s: 0.6}
      - {type: hover, duration_s: 3.0}
      - {type: figure8, half_length_m: 1.5, speed_m_s: 1.0, laps: 2,
         axis_bearing_rad: 0.0, max_accel_m_s2: 1.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
expect:
  tracking.n.mean: {min: -0.15, max: 0.15}
  tracking.e.mean: {min: -0.15, max: 0.15}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.2}
  tracking.e.std: {max: 0.2}
  tracking.d.std: {max: 0.05}
  estimation.n.std: {max: 0.06}
  estimation.e.std: {max: 0.06}
  estimation.u.std: {max: 0.15}
  estimation.v.std: {max: 0.15}
  tracking.n.samples: {min: 1300}
