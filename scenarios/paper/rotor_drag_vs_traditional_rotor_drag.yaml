# The report's Section II-C2 accelerometer model (eq. (21)-(22)): on a multirotor the
# body x/y accelerometers measure rotor drag, -lambda_1 / m (sum omega) u and v, not
# rotated gravity. This flight (a figure-eight at 1 m/s, where u and v change all the
# time, with the report's online 2 Hz camera, 0.1 s processing and 0.19 +- 0.06 s
# link delay, so the IMU model carries the estimate between fixes) uses that rotor-drag
# IMU update; rotor_drag_vs_traditional_traditional.yaml flies the same flight with the
# traditional (zero linear acceleration) model. Both fuse every camera fix (no
# innovation gate), so that the traditional model's poorer estimate does not get its
# fixes rejected and both fly the whole figure-eight.
name: rotor_drag_vs_traditional_rotor_drag
description: Figure-eight at 1 m/s, rotor-drag accelerometer model.
duration_s: 45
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
  sampling: {rate_hz: 2.0}
  link:
    processing_delay_s: 0.1
    downlink: {mean_s: 0.19, std_s: 0.06}
  noise: {position_std_m: 0.02, heading_std_rad: 0.017}
fsw:
  estimator:
    accel_model: rotor_drag
    cam_gate_chi2: 0             # no innovation gate: both models fly the whole flight
  failsafe:                    # a 2 Hz camera 0.29 +- 0.06 s late leaves fixes up to ~0.9 s old
    camera_lost_hold_s: 2.0
    camera_lost_land_s: 4.0
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.78, max_climb_speed_m_s: 0.4}
      - {type: hover, duration_s: 3.0}
      - {type: figure8, half_length_m: 1.5, speed_m_s: 1.0, laps: 3, axis_bearing_rad: 0.0,
         max_accel_m_s2: 0.5}
      - {type: hover, duration_s: 3.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
