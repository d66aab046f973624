# The "traditional" accelerometer model the report compares against (Section II-C2,
# Beard and McLain): the vehicle's linear acceleration is taken as zero, so the body
# accelerometers are read as rotated gravity and correct roll and pitch. On a
# multirotor they really measure rotor drag, so this model mistakes drag for tilt.
# Same flight and seed as rotor_drag_vs_traditional_rotor_drag.yaml (figure-eight at
# 1 m/s, the report's online 2 Hz camera and delays, no camera innovation gate); only
# estimator.accel_model differs. With the gate on, this model's fixes get rejected and
# the flight ends in the camera-lost failsafe.
name: rotor_drag_vs_traditional_traditional
description: Figure-eight at 1 m/s, traditional (rotated gravity) accelerometer model.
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
    accel_model: traditional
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
