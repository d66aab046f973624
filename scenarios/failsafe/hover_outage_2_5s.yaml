name: hover_outage_2_5s
description: >
  Hover at 1 m; at t = 12 s the MoCap loses the vehicle for 2.5 s: hold on dead
  reckoning 1 s after the last fix, then, fixes fused again for camera_regained_s (1 s) before camera_lost_land_s (3 s):
  the vehicle rejoins the paused plan and completes it (land, idle).
duration_s: 45
seed: 21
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
      - {type: hover, duration_s: 20.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
faults:
  - {type: mocap_outage, t_s: 12.0, duration_s: 2.5}
metrics:
  start_s: 6
expect:
  tracking.n.std: {max: 0.1}
  tracking.e.std: {max: 0.1}
  tracking.d.std: {max: 0.06}
  estimation.n.std: {max: 0.3}
  estimation.e.std: {max: 0.3}
  estimation.d.std: {max: 0.1}
