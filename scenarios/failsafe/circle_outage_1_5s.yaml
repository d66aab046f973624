name: circle_outage_1_5s
description: >
  Two turns of a 1 m circle at 0.5 m/s at 1 m height; at t = 15 s, in the first
  turn, the MoCap loses the vehicle for 1.5 s: hold on dead reckoning 1 s after the
  last fix (the plan's clock paused), then, fixes fused again for camera_regained_s (1 s) before camera_lost_land_s (3 s):
  the vehicle rejoins the paused plan and completes it (land, idle).
duration_s: 60
seed: 22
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
      - {type: hover, duration_s: 2.0}
      - {type: circle, radius_m: 1.0, speed_m_s: 0.5, revolutions: 2, max_accel_m_s2: 0.5}
      - {type: hover, duration_s: 2.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
faults:
  - {type: mocap_outage, t_s: 15.0, duration_s: 1.5}
metrics:
  start_s: 6
expect:
  tracking.n.std: {max: 0.15}
  tracking.e.std: {max: 0.15}
  tracking.d.std: {max: 0.06}
  estimation.n.std: {max: 0.3}
  estimation.e.std: {max: 0.3}
  estimation.d.std: {max: 0.1}
