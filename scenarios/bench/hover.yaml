name: bench_hover
description: >
  The benchmark flight: hover at 1 m for the whole run (physics 1 kHz, IMU 48.8 Hz,
  camera 10 Hz), hexfsw as a separate process. `hexsim bench` sets the duration.
duration_s: 60
seed: 7
initial:
  position_ned_m: [0.0, 0.0, -1.0]
  on_floor: false
rc:
  arm_s: 0.0
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: hover, duration_s: 36000.0}
