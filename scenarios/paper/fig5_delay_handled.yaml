# The report's Fig. 5 (Section II-C3): the fig4_delay_unhandled.yaml flight (camera
# every 0.33 s, each measurement 0.33 s late) with the delay handled as the report
# describes: the estimator rewinds to the image time, fuses it there and re-applies the
# IMU data since (estimator.delay_compensation: true). The report: visibly worse than
# no delay (fig3_no_delay.yaml), but the filter still works, unlike Fig. 4.
name: fig5_delay_handled
description: Figure-eight at 0.8 m/s and a 0.8 m climb and descent, camera every 0.33 s delayed 0.33 s, fused at its image time.
duration_s: 48
seed: 1
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  psi_rad: 0.0
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
  extern_switch: true
ground_station:
  sampling: {rate_hz: 3.0303030303}
  link:
    processing_delay_s: 0.33
    downlink: {mean_s: 0.0, std_s: 0.0}
    uplink: {mean_s: 0.0, std_s: 0.0}
  noise: {position_std_m: 0.02, heading_std_rad: 0.017}
fsw:
  estimator:
    cam_gate_chi2: 0             # no innovation gate (as in the report): every fix is fused
    delay_compensation: true
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.78, max_climb_speed_m_s: 0.4}
      - {type: hover, duration_s: 3.0}
      - {type: figure8, half_length_m: 1.5, speed_m_s: 0.8, laps: 2, axis_bearing_rad: 0.0,
         max_accel_m_s2: 0.5}
      - {type: smooth_line, end_ned_m: [0.0, 0.0, -1.8], max_speed_m_s: 0.6, max_accel_m_s2: 0.6,
         hover_before_s: 1.0, hover_after_s: 1.0}
      - {type: smooth_line, end_ned_m: [0.0, 0.0, -1.0], max_speed_m_s: 0.6, max_accel_m_s2: 0.6,
         hover_after_s: 2.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
