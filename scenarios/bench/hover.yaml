name: bench_hover
description: >
  The benchmark flight: take off to 1 m and hover for the rest of the run (physics
  1 kHz, IMU about 45 Hz, camera 10 Hz), hexfsw as a separate process. `hexsim bench`
  sets the duration.
duration_s: 60
seed: 7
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
      - {type: hover, duration_s: 36000.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
