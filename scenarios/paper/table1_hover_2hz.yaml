# The report's Table I flight (Section IV): hover about n, e, d = 1.5, -0.5, -0.5 with
# pseudo-camera updates at 2 Hz, 0.1 s image processing before sending and a
# 0.19 +- 0.06 s wireless link delay, camera noise as intended (0.02 m, 0.017 rad).
# The vehicle takes off from the floor below the hover point (its reference point
# rests at d = -0.22 m), hovers 40 s and lands; metrics start after the climb has
# settled. Compare with table3_hover_10hz.yaml (same flight, 10 Hz camera).
name: table1_hover_2hz
description: Hover at (1.5, -0.5, -0.5) with 2 Hz camera, the report's delays and noise.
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
  sampling: {rate_hz: 2.0}
  link:
    processing_delay_s: 0.1
    downlink: {mean_s: 0.19, std_s: 0.06}
  noise: {position_std_m: 0.02, heading_std_rad: 0.017}
fsw:
  failsafe:                    # a 2 Hz camera 0.29 +- 0.06 s late leaves fixes up to ~0.9 s old
    camera_lost_hold_s: 2.0    # in normal operation; one stale or gated fix must not count as lost
    camera_lost_land_s: 4.0
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.28, max_climb_speed_m_s: 0.3}
      - {type: hover, duration_s: 40.0}
      - {type: land, descent_speed_m_s: 0.2, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
