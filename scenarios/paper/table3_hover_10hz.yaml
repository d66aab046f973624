# The report's Table III (Section IV): the Table I hover about n, e, d = 1.5, -0.5, -0.5
# with the camera at 10 Hz instead of 2 Hz, same 0.1 s processing, 0.19 +- 0.06 s link
# delay and camera noise (0.02 m, 0.017 rad). The report expected "excellent estimation
# performance" at 10 Hz; this flight also checks the closed-loop control (hover
# tracking error |mean| < 5 cm and std < 5 cm per axis).
name: table3_hover_10hz
description: Hover at (1.5, -0.5, -0.5) with 10 Hz camera, the report's delays and noise.
duration_s: 50
seed: 1
initial:
  position_ned_m: [1.5, -0.5, 0.0]
  psi_rad: 0.0
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
  extern_switch: true
ground_station:
  sampling: {rate_hz: 10.0}
  link:
    processing_delay_s: 0.1
    downlink: {mean_s: 0.19, std_s: 0.06}
  noise: {position_std_m: 0.02, heading_std_rad: 0.017}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.28, max_climb_speed_m_s: 0.3}
      - {type: hover, duration_s: 40.0}
      - {type: land, descent_speed_m_s: 0.2, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
