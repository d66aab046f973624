# The report's second bug (Section IV): the pseudo-camera noise was scaled by the
# variance instead of its square root, so the position noise had a standard deviation
# of 0.0004 m instead of 0.02 m and the heading noise 0.0003 rad instead of 0.017 rad.
# This is the table3_hover_10hz.yaml flight (10 Hz camera, the report's delays) with
# that bug reproduced (ground_station.faults.noise_std_as_variance: true); the filter
# still assumes the intended 0.02 m / 0.017 rad.
name: bug_variance_noise
description: The Table III hover with the noise bug, unit noise scaled by the variance.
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
  faults: {noise_std_as_variance: true}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.28, max_climb_speed_m_s: 0.3}
      - {type: hover, duration_s: 40.0}
      - {type: land, descent_speed_m_s: 0.2, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
